/**
 * The evolved gaits that ship with the app (`public/genomes/`, run files made by `npm run
 * experiments -- --ship` or the CLI): a visitor sees a gait before evolving one. Each character
 * goes forward (`<character>-forward.json`, its preset's best run: the quadruped's a running
 * walk), the quadruped trots too (its preset's seed 1; EXPERIMENTS.md, "Session 46"), and it turns
 * left (its turn preset's seed 3, a trot; "Session 50").
 */
import { characterIds } from '../characters/registry.ts';
import type { Result } from '../core/settings.ts';
import { readRunFile, type LoadedRun } from './run-files.ts';

export interface DemoGait {
  /** The menu's value: the character's id for its forward gait. */
  id: string;
  label: string;
  /** What the status line calls it. */
  name: string;
  file: string;
}

export const DEMO_GAITS: readonly DemoGait[] = [
  ...characterIds.map((character) => ({
    id: character,
    label: `${character[0].toUpperCase()}${character.slice(1)}, evolved to go forward`,
    name: `the evolved ${character}`,
    file: `${character}-forward.json`,
  })),
  { id: 'quadruped-trot', label: 'Quadruped, evolved to go forward: a trot', name: "the quadruped's trot", file: 'quadruped-trot.json' },
  { id: 'quadruped-left', label: 'Quadruped, evolved to turn left', name: "the quadruped's left turn", file: 'quadruped-left.json' },
];

/** Fetches and checks a shipped gait by its id; the error says what went wrong, in words. */
export async function loadDemoGait(id: string, base: string = document.baseURI): Promise<Result<LoadedRun & { gait: DemoGait }>> {
  const gait = DEMO_GAITS.find((g) => g.id === id);
  if (!gait) return { ok: false, error: `no evolved gait ships as '${id}'` };
  const url = new URL(`genomes/${gait.file}`, base);
  let text: string;
  try {
    const response = await fetch(url);
    if (!response.ok) return { ok: false, error: `could not fetch ${gait.name} (HTTP ${response.status})` };
    text = await response.text();
  } catch (err) {
    return { ok: false, error: `could not fetch ${gait.name}: ${err instanceof Error ? err.message : String(err)}` };
  }
  const run = readRunFile(text);
  return run.ok ? { ok: true, value: { ...run.value, gait } } : { ok: false, error: `${gait.name} is damaged: ${run.error}` };
}
