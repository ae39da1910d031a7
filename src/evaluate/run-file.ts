/**
 * `run.json`, the file a CLI run writes and `replay`, the app and the gallery read: settings
 * and seed, one history row per generation, the best genome with its terms and URL, totals.
 */
import { emptyTerms, type FitnessTerms } from '../core/fitness.ts';
import type { CharacterSpec } from '../core/character.ts';
import { checkGenome, encodeGenomeFragment } from '../core/genome-url.ts';
import { FINGERPRINT_PATTERN } from '../core/model-fingerprint.ts';
import { validateSettings, type Result, type Settings } from '../core/settings.ts';
import { esStateFromJSON, esStateToJSON, stepSizeRange, type EsStateJSON } from '../core/es/index.ts';
import { controllerShape } from '../sim/sensors.ts';
import { esConfigFor, type EvolutionResult, type GenerationRecord, type RunStopReason, type SavedRun, type Starts, type Validation } from './evolution.ts';
import { MUJOCO_VERSION } from '../../wasm/mujoco.ts';

export const RUN_FILE_FORMAT = 'evogait-run';
export const RUN_FILE_VERSION = 1;

export interface RunFile {
  format: typeof RUN_FILE_FORMAT;
  version: number;
  mujoco: string;
  /** The fingerprint of the character's model its terms were measured on (model-fingerprint.ts); absent in older files. */
  model?: string;
  settings: Settings;
  seed: number;
  /** Which operators ran where the paper's and ours differ. */
  operators: { stepSizeRule: string; stepRule: string; fallFactor: number; init: string; restartAfter: number };
  history: GenerationRecord[];
  /** The run's best: the final pick where the run validated its leaders (`validation`), else the leader. */
  best: { genome: number[]; fitness: number; terms: FitnessTerms; url: string };
  /** The leader by training's scores, where a validation picked `best`: what a resumed run goes on from. */
  leader?: { genome: number[]; fitness: number; terms: FitnessTerms };
  /** Leaders of the finished series of disturbed starts, kept for the validation. */
  hallOfFame?: { generation: number; genome: number[]; fitness: number }[];
  validation?: Validation;
  /** Where the run began from independent starts: each one's leader fitness when compared, and the one kept. */
  starts?: Starts;
  /** `steps`: the physics steps of every trial (older files counted the nominal episodes' alone). */
  stats: { evaluations: number; steps: number; wallSeconds: number; workers: number };
  stopReasons: RunStopReason[];
  /** The strategy's whole state, so `evolve --resume` continues exactly; absent in a file of a lone genome. */
  state?: EsStateJSON;
}

export function toRunFile(result: EvolutionResult, workers: number): RunFile {
  const s = result.settings;
  return {
    format: RUN_FILE_FORMAT,
    version: RUN_FILE_VERSION,
    mujoco: MUJOCO_VERSION,
    model: result.model,
    settings: s,
    seed: s.seed,
    operators: {
      stepSizeRule: s.evolution.stepSizeRule,
      stepRule: s.fitness.stepRule,
      fallFactor: s.fitness.fallFactor,
      init: s.controller.init,
      restartAfter: s.evolution.restartAfter,
    },
    history: result.history,
    best: {
      genome: Array.from(result.best.genome),
      fitness: result.best.fitness,
      terms: result.best.terms,
      url: '#' + encodeGenomeFragment(s, result.best.genome, result.model),
    },
    ...(result.leader ? { leader: { genome: Array.from(result.leader.genome), fitness: result.leader.fitness, terms: result.leader.terms } } : {}),
    ...(result.hallOfFame.length ? { hallOfFame: result.hallOfFame.map((c) => ({ generation: c.generation, genome: Array.from(c.genome), fitness: c.fitness })) } : {}),
    ...(result.validation ? { validation: result.validation } : {}),
    ...(result.starts ? { starts: result.starts } : {}),
    stats: { evaluations: result.stats.evaluations, steps: result.stats.physicsSteps, wallSeconds: result.stats.wallSeconds, workers },
    stopReasons: result.stopReasons,
    state: esStateToJSON(result.state),
  };
}

/** The run file as a run to resume. */
export function savedRun(run: RunFile): SavedRun {
  // From the leader, not the pick: a resumed run goes on as if it had never stopped, and picks anew at its end.
  const best = run.leader ?? run.best;
  return {
    settings: run.settings,
    state: esStateFromJSON(run.state),
    history: run.history,
    best: { genome: Float32Array.from(best.genome), fitness: best.fitness, terms: best.terms },
    hallOfFame: (run.hallOfFame ?? []).map((c) => ({ generation: c.generation, genome: Float32Array.from(c.genome), fitness: c.fitness })),
    ...(run.starts ? { starts: run.starts } : {}),
    stats: { evaluations: run.stats.evaluations, physicsSteps: run.stats.steps, wallSeconds: run.stats.wallSeconds },
  };
}

/** NaN and ±Infinity are not JSON: write them as strings so a run file round-trips. */
export function stringifyRunFile(run: RunFile): string {
  return JSON.stringify(run, (_k, v) => (typeof v === 'number' && !Number.isFinite(v) ? String(v) : v), 2) + '\n';
}

/** Undoes `stringifyRunFile`'s strings for non-finite numbers in a flat record. */
function revive(record: object): Record<string, unknown> {
  const out: Record<string, unknown> = {};
  for (const [k, v] of Object.entries(record)) out[k] = v === 'NaN' || v === 'Infinity' || v === '-Infinity' ? Number(v) : v;
  return out;
}

/** Reads a run file of unknown origin; never throws. */
export function parseRunFile(text: string, knownCharacters: readonly string[]): Result<RunFile> {
  let raw: unknown;
  try {
    raw = JSON.parse(text);
  } catch (err) {
    return { ok: false, error: `not a JSON file (${err instanceof Error ? err.message : String(err)})` };
  }
  if (typeof raw !== 'object' || raw === null || Array.isArray(raw)) return { ok: false, error: 'a run file holds a JSON object' };
  const r = raw as Record<string, unknown>;
  if (r.format !== RUN_FILE_FORMAT) {
    const format = r.format === undefined ? 'it has no format' : `format is ${JSON.stringify(r.format).slice(0, 40)}`;
    return { ok: false, error: `not an evogait run file (${format}, expected "${RUN_FILE_FORMAT}")` };
  }
  if (r.version !== RUN_FILE_VERSION) return { ok: false, error: `run file version ${JSON.stringify(r.version)} is not supported (this evogait reads ${RUN_FILE_VERSION})` };
  if (r.model !== undefined && !(typeof r.model === 'string' && FINGERPRINT_PATTERN.test(r.model))) {
    return { ok: false, error: `the run file's model fingerprint must be eight hex digits; got ${JSON.stringify(r.model).slice(0, 40)}` };
  }
  const settings = validateSettings(r.settings, knownCharacters);
  if (!settings.ok) return { ok: false, error: `bad settings in the run file: ${settings.error}` };
  const best = parseBest(r.best, 'best');
  if (!best.ok) return best;
  const leader = r.leader === undefined ? undefined : parseBest(r.leader, 'leader');
  if (leader && !leader.ok) return leader;
  const hallOfFame = parseHallOfFame(r.hallOfFame, best.value.genome.length);
  if (!hallOfFame.ok) return hallOfFame;
  const validation = parseValidation(r.validation);
  if (!validation.ok) return validation;
  const starts = parseStarts(r.starts);
  if (!starts.ok) return starts;
  if (!Array.isArray(r.history)) return { ok: false, error: 'the run file has no history list' };
  const history: GenerationRecord[] = [];
  for (const [i, row] of r.history.entries()) {
    const h = typeof row === 'object' && row !== null ? revive(row) : {};
    if (!['generation', 'best', 'mean', 'sigma'].every((k) => typeof h[k] === 'number')) {
      return { ok: false, error: `history row ${i} of the run file must hold the numbers generation, best, mean and sigma` };
    }
    history.push(h as unknown as GenerationRecord);
  }
  if (r.state !== undefined) {
    try {
      esStateFromJSON(r.state);
    } catch (err) {
      return { ok: false, error: `the run file's strategy state is damaged: ${err instanceof Error ? err.message : String(err)}` };
    }
  }
  const { validation: _unchecked, starts: _unread, ...rest } = r;
  return {
    ok: true,
    value: {
      ...(rest as unknown as RunFile),
      settings: settings.value,
      history,
      best: { ...best.value, url: typeof (r.best as { url?: unknown }).url === 'string' ? (r.best as { url: string }).url : '' },
      ...(leader ? { leader: leader.value } : {}),
      ...(hallOfFame.value.length ? { hallOfFame: hallOfFame.value } : {}),
      ...(validation.value ? { validation: validation.value } : {}),
      ...(starts.value ? { starts: starts.value } : {}),
    },
  };
}

/**
 * A parsed run file checked for replaying or resuming as `spec`: the run to go on with (undefined
 * where it holds no strategy state), or why it cannot be used. Its best and its leader must fit
 * the character's network, and a strategy state must come with the stats that go on counting,
 * hold a population of the settings' size and a best, every genome fitting, be at its history's
 * last generation and keep σ in its rule's range. So a bad file is refused up front, not tripped
 * over later (the page's import and the CLI's resume alike).
 */
export function checkedRun(file: RunFile, spec: CharacterSpec): Result<SavedRun | undefined> {
  const not = (error: string): Result<SavedRun | undefined> => ({ ok: false, error });
  const { settings } = file;
  const shape = controllerShape(spec, settings.controller);
  for (const [name, entry] of [['best', file.best], ['leader', file.leader]] as const) {
    const problem = entry && checkGenome(shape, entry.genome);
    if (problem) return not(`its ${name} genome does not fit the ${settings.character}: ${problem}`);
  }
  if (file.state === undefined) return { ok: true, value: undefined };
  const stats = file.stats as Partial<RunFile['stats']> | undefined;
  if (!stats || !['evaluations', 'steps', 'wallSeconds'].every((k) => typeof stats[k as keyof RunFile['stats']] === 'number')) {
    return not('its stats must hold the numbers evaluations, steps and wallSeconds');
  }
  const saved = savedRun(file);
  const { state } = saved;
  const { population } = state;
  const config = esConfigFor(settings, spec, shape);
  if (population.length !== config.populationSize) return not(`its strategy state holds ${population.length} genomes; its settings make a population of ${config.populationSize}`);
  const misfit = population.findIndex((g) => checkGenome(shape, g) !== undefined);
  if (misfit >= 0) return not(`genome ${misfit} of its strategy state does not fit the ${settings.character}: ${checkGenome(shape, population[misfit])}`);
  const bestMisfit = state.bestGenome && checkGenome(shape, state.bestGenome);
  if (bestMisfit) return not(`the best genome of its strategy state does not fit the ${settings.character}: ${bestMisfit}`);
  const last = file.history.at(-1)?.generation;
  if (state.generation !== last) return not(`its strategy state is at generation ${state.generation}, its history at ${last ?? 'none'}`);
  const [least, most] = stepSizeRange(config);
  if (!(state.stepSize >= least && state.stepSize <= most)) return not(`its strategy state's step size σ = ${state.stepSize} lies outside [${least}, ${most}]`);
  return { ok: true, value: saved };
}

/** The independent starts' record: each one's leader fitness (a number, or a non-finite one's string), and the one kept. */
function parseStarts(raw: unknown): Result<Starts | undefined> {
  if (raw === undefined) return { ok: true, value: undefined };
  const v = typeof raw === 'object' && raw !== null ? (raw as Record<string, unknown>) : undefined;
  const best = Array.isArray(v?.best) ? Object.values(revive(v.best)) : [];
  if (!v || best.length < 2 || !best.every((b) => typeof b === 'number')) {
    return { ok: false, error: "the run file's starts must list the leader fitness of each of at least 2 starts" };
  }
  if (!Number.isInteger(v.chosen) || (v.chosen as number) < 0 || (v.chosen as number) >= best.length) {
    return { ok: false, error: `the run file's kept start must be the index of one of its ${best.length} starts` };
  }
  return { ok: true, value: { best: best as number[], chosen: v.chosen as number } };
}

/** The largest float32: genes are float32 values, so a larger number is no gene. */
const FLOAT32_MAX = 3.4028234663852886e38;

/** A genome as a run file lists it. */
function isGenome(genome: unknown, length?: number): genome is number[] {
  return Array.isArray(genome) && genome.length <= 4096 && (length === undefined || genome.length === length) && genome.every((g) => typeof g === 'number' && Math.abs(g) <= FLOAT32_MAX);
}

/** The run file's `best` or `leader`: a genome with its fitness and terms. */
function parseBest(raw: unknown, name: string): Result<{ genome: number[]; fitness: number; terms: FitnessTerms }> {
  const best = raw as Record<string, unknown> | undefined;
  const terms = typeof best?.terms === 'object' && best.terms !== null ? revive(best.terms) : {};
  const blank = emptyTerms() as unknown as Record<string, unknown>;
  const wrong = Object.keys(terms).find((k) => k in blank && typeof terms[k] !== typeof blank[k]);
  if (wrong) return { ok: false, error: `the ${name}'s fitness term ${wrong} in the run file has the wrong type` };
  if (typeof best !== 'object' || best === null || !Array.isArray(best.genome)) return { ok: false, error: `the run file has no ${name} genome` };
  if (!isGenome(best.genome)) return { ok: false, error: `the ${name} genome of the run file must be a list of at most 4096 numbers, each within a float32's range (±3.4e38)` };
  return { ok: true, value: { genome: best.genome, fitness: Number(best.fitness), terms: { ...emptyTerms(), ...(terms as Partial<FitnessTerms>) } } };
}

function parseHallOfFame(raw: unknown, genes: number): Result<NonNullable<RunFile['hallOfFame']>> {
  if (raw === undefined) return { ok: true, value: [] };
  if (!Array.isArray(raw)) return { ok: false, error: 'the hall of fame of the run file must be a list' };
  const out: NonNullable<RunFile['hallOfFame']> = [];
  for (const [i, entry] of raw.entries()) {
    const e = typeof entry === 'object' && entry !== null ? revive(entry) : {};
    if (typeof e.generation !== 'number' || typeof e.fitness !== 'number' || !isGenome(e.genome, genes)) {
      return { ok: false, error: `entry ${i} of the run file's hall of fame must hold a generation, a fitness and a genome of ${genes} numbers within a float32's range` };
    }
    out.push({ generation: e.generation, genome: e.genome, fitness: e.fitness });
  }
  return { ok: true, value: out };
}

/** The final pick's record: how many held-out starts, each candidate's scores, which one won. */
function parseValidation(raw: unknown): Result<Validation | undefined> {
  if (raw === undefined) return { ok: true, value: undefined };
  const v = typeof raw === 'object' && raw !== null ? (raw as Record<string, unknown>) : undefined;
  if (!v || !Number.isInteger(v.trials) || (v.trials as number) < 1) return { ok: false, error: "the run file's validation must give its held-out trials as a whole number ≥ 1" };
  if (!Array.isArray(v.candidates) || v.candidates.length === 0) return { ok: false, error: "the run file's validation must list its candidates" };
  const candidates: Validation['candidates'] = [];
  for (const [i, entry] of v.candidates.entries()) {
    const c = typeof entry === 'object' && entry !== null ? revive(entry) : {};
    if (!['generation', 'fitness', 'validation'].every((k) => typeof c[k] === 'number')) {
      return { ok: false, error: `candidate ${i} of the run file's validation must hold the numbers generation, fitness and validation` };
    }
    candidates.push({ generation: c.generation as number, fitness: c.fitness as number, validation: c.validation as number });
  }
  if (!Number.isInteger(v.chosen) || (v.chosen as number) < 0 || (v.chosen as number) >= candidates.length) {
    return { ok: false, error: `the run file's validation must name its pick as a candidate's index, 0 to ${candidates.length - 1}` };
  }
  return { ok: true, value: { trials: v.trials as number, candidates, chosen: v.chosen as number } };
}
