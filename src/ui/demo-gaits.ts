/**
 * The evolved gaits that ship with the app (`public/genomes/<character>-forward.json`, run files
 * made by `npm run experiments -- --ship` or the CLI): a visitor sees a gait before evolving one.
 */
import { characterIds } from '../characters/registry.ts';
import type { Result } from '../core/settings.ts';
import { readRunFile, type LoadedRun } from './run-files.ts';

export const DEMO_GAITS: readonly { character: string; label: string }[] = characterIds.map((character) => ({
  character,
  label: `${character[0].toUpperCase()}${character.slice(1)}, evolved to go forward`,
}));

/** Fetches and checks a shipped gait; the error says what went wrong, in words. */
export async function loadDemoGait(character: string, base: string = document.baseURI): Promise<Result<LoadedRun>> {
  if (!characterIds.includes(character as (typeof characterIds)[number])) return { ok: false, error: `no evolved gait ships for '${character}'` };
  const url = new URL(`genomes/${character}-forward.json`, base);
  let text: string;
  try {
    const response = await fetch(url);
    if (!response.ok) return { ok: false, error: `could not fetch the evolved ${character} (HTTP ${response.status})` };
    text = await response.text();
  } catch (err) {
    return { ok: false, error: `could not fetch the evolved ${character}: ${err instanceof Error ? err.message : String(err)}` };
  }
  const run = readRunFile(text);
  return run.ok ? run : { ok: false, error: `the evolved ${character} is damaged: ${run.error}` };
}
