/**
 * A character's spec and MJCF in a browser thread (the page or a Web Worker): the spec from the
 * registry, the MJCF fetched from `models/` under a base URL. The page passes its own base
 * (`document.baseURI`) to the workers, whose script lives elsewhere in the build, so both
 * fetch the same file wherever the site is hosted.
 */
import { getCharacter } from './registry.ts';
import type { CharacterSpec } from './types.ts';

/** The URL of `models/` under a page's base URL. */
export function modelsBaseOf(pageBase: string): string {
  return new URL('models/', pageBase).href;
}

/** Fetches each character's MJCF once per thread; a failed fetch is retried on the next call. */
export function browserCharacterSource(modelsBase: string): (id: string) => Promise<{ spec: CharacterSpec; xml: string }> {
  const cache = new Map<string, Promise<string>>();
  return async (id: string) => {
    const spec = getCharacter(id);
    let xml = cache.get(spec.id);
    if (!xml) {
      xml = fetchText(new URL(spec.modelFile, modelsBase), spec.id);
      cache.set(spec.id, xml);
      xml.catch(() => cache.delete(spec.id));
    }
    return { spec, xml: await xml };
  };
}

/** A model is a few kB: a server that has not sent one in this time is not going to (a browser would wait minutes). */
export const MODEL_FETCH_MS = 60_000;

async function fetchText(url: URL, id: string): Promise<string> {
  const why = (err: unknown) => {
    const timedOut = err instanceof Error && err.name === 'TimeoutError';
    return new Error(`Could not fetch the ${id} model (${url.pathname}): ${timedOut ? `no answer in ${MODEL_FETCH_MS / 1000} s` : err instanceof Error ? err.message : String(err)}`);
  };
  let text: string;
  try {
    const res = await fetch(url, { signal: AbortSignal.timeout(MODEL_FETCH_MS) });
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    text = await res.text();
  } catch (err) {
    throw why(err);
  }
  // Many static hosts answer a missing file with the site's index page, and HTTP 200.
  if (/^\s*(<!doctype\s+html|<html[\s>])/i.test(text)) {
    throw new Error(`Could not fetch the ${id} model (${url.pathname}): the server sent a web page, not the model; is the models/ folder deployed?`);
  }
  return text;
}
