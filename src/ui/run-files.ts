/**
 * Run files in the page: reading one of unknown origin (an imported file, an entry of browser
 * storage) into what the app can replay or resume, and writing a lone genome in the CLI's
 * format, so a file goes both ways between `evogait` and the app.
 *
 * Reading never throws. Beyond `parseRunFile`'s checks it checks what the page would otherwise
 * trip over later (`checkedRun`, as the CLI's resume does), so a bad file is refused up front
 * and nothing changes.
 */
import { characterIds, getCharacter, modelFingerprintOf } from '../characters/registry.ts';
import { encodeGenomeFragment } from '../core/genome-url.ts';
import type { Result, Settings } from '../core/settings.ts';
import type { Best, GenerationRecord, SavedRun } from '../evaluate/evolution.ts';
import { RUN_FILE_FORMAT, RUN_FILE_VERSION, checkedRun, parseRunFile, stringifyRunFile, type RunFile } from '../evaluate/run-file.ts';
import type { EntrySummary } from './saved-runs.ts';
import { MUJOCO_VERSION } from '../../wasm/mujoco.ts';

/** Files larger than this are refused before they are read (a quadruped run of 250 is ~2 MB). */
export const MAX_RUN_FILE_BYTES = 64 * 1024 * 1024;

export interface LoadedRun {
  file: RunFile;
  settings: Settings;
  best: Best;
  /** The run to go on with, when the file holds the strategy's state. */
  resume: SavedRun | undefined;
  summary: EntrySummary;
}

/** Reads a run file's text; the error says what is wrong with it. */
export function readRunFile(text: string): Result<LoadedRun> {
  const parsed = parseRunFile(text, characterIds);
  if (!parsed.ok) return parsed;
  const file = parsed.value;
  const settings = file.settings;
  const checked = checkedRun(file, getCharacter(settings.character));
  if (!checked.ok) return checked;
  const best: Best = { genome: Float32Array.from(file.best.genome), fitness: file.best.fitness, terms: file.best.terms };
  const resume = checked.value;
  return { ok: true, value: { file, settings, best, resume, summary: summaryOf(file) } };
}

/** A lone genome as a run file: settings, best and the history it came with, no strategy state. */
export function genomeFileText(settings: Settings, best: Best, history: readonly GenerationRecord[]): string {
  const s = settings;
  const file: RunFile = {
    format: RUN_FILE_FORMAT,
    version: RUN_FILE_VERSION,
    mujoco: MUJOCO_VERSION,
    model: modelFingerprintOf(s.character),
    settings: s,
    seed: s.seed,
    operators: { stepSizeRule: s.evolution.stepSizeRule, stepRule: s.fitness.stepRule, fallFactor: s.fitness.fallFactor, init: s.controller.init, restartAfter: s.evolution.restartAfter },
    history: [...history],
    best: { genome: Array.from(best.genome), fitness: best.fitness, terms: best.terms, url: '#' + encodeGenomeFragment(s, best.genome, modelFingerprintOf(s.character)) },
    stats: { evaluations: 0, steps: 0, wallSeconds: 0, workers: 0 },
    stopReasons: [],
    state: undefined,
  };
  return stringifyRunFile(file);
}

export function summaryOf(file: RunFile): EntrySummary {
  const last = file.history[file.history.length - 1];
  return {
    character: file.settings.character,
    command: file.settings.fitness.command,
    seed: file.settings.seed,
    generation: last ? last.generation : -1,
    fitness: file.best.fitness,
    resumable: file.state !== undefined,
  };
}

/** A file name for an entry: letters, digits, dots, dashes and underscores only. */
export function fileNameOf(name: string): string {
  const safe = name.replace(/[^A-Za-z0-9._-]+/g, '_').replace(/^[._]+/, '').slice(0, 100);
  return `${safe || 'evogait-run'}.json`;
}
