/**
 * The view page's address: `?serve=` takes only a ws: address on this machine, the hosts
 * view.html's Content-Security-Policy lets it reach (any other it would block without a word,
 * and the view would wait for nothing); `?app=` takes an app page's hex source.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { SERVE_HOSTS, checkAppSource, checkServeUrl } from '../../src/ui/view-source.ts';

describe('checkServeUrl', () => {
  it('takes what evogait evolve --serve prints, and localhost', () => {
    expect(checkServeUrl('ws://127.0.0.1:8765')).toEqual({ ok: true, value: 'ws://127.0.0.1:8765/' });
    expect(checkServeUrl('ws://localhost:9000/')).toEqual({ ok: true, value: 'ws://localhost:9000/' });
  });

  it.each([
    ['garbage', 'serve must be a WebSocket address such as ws://127.0.0.1:8765; got "garbage"'],
    ['http://127.0.0.1:8765', 'serve must be a ws:// address, such as ws://127.0.0.1:8765; got "http:"'],
    ['wss://127.0.0.1:8765', 'serve must be a ws:// address, such as ws://127.0.0.1:8765; got "wss:"'],
    ['ws://[::1]:8765', 'serve must be an address on this machine (127.0.0.1 or localhost), where evogait evolve --serve listens; got "[::1]"'],
    ['ws://example.com:8765', 'serve must be an address on this machine (127.0.0.1 or localhost), where evogait evolve --serve listens; got "example.com"'],
  ])('refuses %s, saying why', (text, error) => {
    expect(checkServeUrl(text)).toEqual({ ok: false, error });
  });

  it("takes only hosts that view.html's policy lets it connect to", () => {
    const csp = /connect-src ([^;"]*)/.exec(readFileSync('view.html', 'utf8'))![1].split(' ');
    expect(csp.filter((s) => s.startsWith('ws')).sort()).toEqual(SERVE_HOSTS.map((host) => `ws://${host}:*`).sort());
  });
});

describe('checkAppSource', () => {
  it('takes none, or hex digits', () => {
    expect(checkAppSource(null)).toEqual({ ok: true, value: undefined });
    expect(checkAppSource('0a1b2c3d4e5f6789')).toEqual({ ok: true, value: '0a1b2c3d4e5f6789' });
    expect(checkAppSource('<b>')).toEqual({ ok: false, error: 'app must name an app page by the hex digits its View button gives; got "<b>"' });
  });
});
