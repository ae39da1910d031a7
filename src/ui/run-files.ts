/**
 * Run files in the page: reading one of unknown origin (an imported file, an entry of browser
 * storage) into what the app can replay or resume, and writing a lone genome in the CLI's
 * format, so a file goes both ways between `evogait` and the app.
 *
 * Reading never throws. Beyond `parseRunFile`'s checks it checks what the page would otherwise
 * trip over later: the best genome must fit its character's network, and a saved strategy
 * state must fit the settings, so a bad file is refused up front and nothing changes.
 */
import { characterIds, getCharacter, modelFingerprintOf } from '../characters/registry.ts';
import { checkGenome, encodeGenomeFragment } from '../core/genome-url.ts';
import type { Result, Settings } from '../core/settings.ts';
import { esConfigFor, type Best, type GenerationRecord, type SavedRun } from '../evaluate/evolution.ts';
import { RUN_FILE_FORMAT, RUN_FILE_VERSION, parseRunFile, savedRun, stringifyRunFile, type RunFile } from '../evaluate/run-file.ts';
import { controllerShape } from '../sim/sensors.ts';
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
  const spec = getCharacter(settings.character);
  const shape = controllerShape(spec, settings.controller);
  const problem = checkGenome(shape, file.best.genome);
  if (problem) return { ok: false, error: `its best genome does not fit the ${settings.character}: ${problem}` };
  const best: Best = { genome: Float32Array.from(file.best.genome), fitness: file.best.fitness, terms: file.best.terms };
  let resume: SavedRun | undefined;
  if (file.state !== undefined) {
    const stats = file.stats as Partial<RunFile['stats']> | undefined;
    if (!stats || !['evaluations', 'steps', 'wallSeconds'].every((k) => typeof stats[k as keyof RunFile['stats']] === 'number')) {
      return { ok: false, error: 'its stats must hold the numbers evaluations, steps and wallSeconds' };
    }
    resume = savedRun(file);
    const config = esConfigFor(settings, spec, shape);
    const population = resume.state.population;
    if (population.length !== config.populationSize) {
      return { ok: false, error: `its strategy state holds ${population.length} genomes; its settings make a population of ${config.populationSize}` };
    }
    const misfit = population.findIndex((g) => checkGenome(shape, g) !== undefined);
    if (misfit >= 0) return { ok: false, error: `genome ${misfit} of its strategy state does not fit the ${settings.character}: ${checkGenome(shape, population[misfit])}` };
  }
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
