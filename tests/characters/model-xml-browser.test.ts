/** The browser's model source against what static hosts answer: a file, an error, or their index page for a missing file. */
import { afterEach, describe, expect, it, vi } from 'vitest';
import { MODEL_FETCH_MS, browserCharacterSource } from '../../src/characters/model-xml-browser.ts';

const answer = (status: number, body: string) => vi.fn(async () => new Response(body, { status, headers: { 'content-type': status === 200 && body.startsWith('<mujoco') ? 'application/xml' : 'text/html' } }));

describe('the browser model source', () => {
  afterEach(() => vi.unstubAllGlobals());

  it('returns the MJCF it fetched from models/ under the base, once per character', async () => {
    const fetch = answer(200, '<mujoco model="monoped"/>');
    vi.stubGlobal('fetch', fetch);
    const source = browserCharacterSource('https://example.org/evogait/models/');
    expect((await source('monoped')).xml).toBe('<mujoco model="monoped"/>');
    await source('monoped');
    expect(fetch).toHaveBeenCalledTimes(1);
    expect(String((fetch.mock.calls[0] as unknown[])[0])).toBe('https://example.org/evogait/models/monoped.xml');
  });

  it('says when the server sent a web page (a missing file on many hosts), not a compile error', async () => {
    vi.stubGlobal('fetch', answer(200, '<!DOCTYPE html>\n<html lang="en"><head><script type="module" src="/assets/index.js"></script>'));
    await expect(browserCharacterSource('https://example.org/models/')('biped')).rejects.toThrow(
      'Could not fetch the biped model (/models/biped.xml): the server sent a web page, not the model; is the models/ folder deployed?',
    );
  });

  it('gives up on a server that does not answer, and says so', async () => {
    const fetch = vi.fn(async (_url: URL, init?: RequestInit) => {
      expect(init?.signal, 'the fetch can time out').toBeInstanceOf(AbortSignal);
      throw new DOMException('The operation was aborted due to timeout', 'TimeoutError');
    });
    vi.stubGlobal('fetch', fetch);
    await expect(browserCharacterSource('https://example.org/models/')('monoped')).rejects.toThrow(`Could not fetch the monoped model (/models/monoped.xml): no answer in ${MODEL_FETCH_MS / 1000} s`);
  });

  it('says which HTTP status a failed fetch had, and fetches again on the next call', async () => {
    const fetch = answer(404, 'not here');
    vi.stubGlobal('fetch', fetch);
    const source = browserCharacterSource('https://example.org/models/');
    await expect(source('quadruped')).rejects.toThrow('Could not fetch the quadruped model (/models/quadruped.xml): HTTP 404');
    await expect(source('quadruped')).rejects.toThrow('HTTP 404');
    expect(fetch).toHaveBeenCalledTimes(2);
  });
});
