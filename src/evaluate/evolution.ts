/**
 * The headless loop of the paper: initial oscillating CPGs, then ask → evaluate → tell until a
 * stop reason holds. Used by the CLI and the app alike; the evaluator decides where episodes run.
 * Only the strategy draws random numbers, from generators forked off the run's seed.
 */
import type { CharacterSpec } from '../core/character.ts';
import type { FitnessTerms } from '../core/fitness.ts';
import { ask, initState, makeEsConfig, randomPopulation, rescoreParents, stop, tell, type EsConfig, type EsState, type StopReason } from '../core/es/index.ts';
import { centerCrossingGenome } from '../core/init.ts';
import { alternates, geneMirror, isFree, mirrorGenome, swapRefusal, type GeneMirror } from '../core/mirror.ts';
import { geneBounds, type NetworkShape } from '../core/network.ts';
import { createRng } from '../core/random.ts';
import type { Settings } from '../core/settings.ts';
import { controllerShape, ioMirror, mirroredJointInputs } from '../sim/sensors.ts';
import type { Conditions, Evaluation, Evaluator } from './types.ts';

export interface GenerationRecord {
  generation: number;
  best: number;
  mean: number;
  sigma: number;
}

export interface Best {
  genome: Float32Array;
  fitness: number;
  terms: FitnessTerms;
}

/** The leader of a finished series of disturbed starts: a candidate for the final pick. */
export interface Leader {
  /** The last generation it led. */
  generation: number;
  genome: Float32Array;
  /** Its fitness in that series. */
  fitness: number;
}

/** The final pick: the candidates' scores on the held-out starts, and which one won. */
export interface Validation {
  /** Held-out disturbed starts each candidate met, beside its nominal start. */
  trials: number;
  candidates: { generation: number; fitness: number; validation: number }[];
  /** Index of the pick in `candidates`. */
  chosen: number;
}

export interface Progress extends GenerationRecord {
  evaluations: number;
  physicsSteps: number;
  wallSeconds: number;
  /** Individuals whose evaluation failed this generation. */
  failed: number;
  best: number;
  bestSoFar: Best;
  /** While independent starts compete (`starts` > 1): the start, from 0, this generation belongs to. */
  start?: number;
}

/** How the independent starts ended: each one's leader fitness when they were compared, and the one kept. */
export interface Starts {
  best: number[];
  chosen: number;
}

export interface EvolutionResult {
  settings: Settings;
  /** The fingerprint of the character's model the run was evaluated on (model-fingerprint.ts). */
  model: string;
  shape: NetworkShape;
  history: GenerationRecord[];
  /** The final pick where the run validated its leaders (its fitness the held-out score), else the leader. */
  best: Best;
  /** The leader by training's scores, where the validation picked `best`. */
  leader?: Best;
  /** Leaders of the finished series (kept only for a validation). */
  hallOfFame: Leader[];
  validation?: Validation;
  /** Where the run began from several independent starts; the history is the kept one's. */
  starts?: Starts;
  stopReasons: RunStopReason[];
  /** Every evaluation the run made, the dropped starts' included. */
  stats: { evaluations: number; physicsSteps: number; wallSeconds: number };
  state: EsState;
}

/** What `EvolutionRun.resume` needs: the parts of a result that a run file keeps. */
export type SavedRun = Pick<EvolutionResult, 'settings' | 'state' | 'history' | 'best' | 'stats'> & Partial<Pick<EvolutionResult, 'hallOfFame' | 'starts'>>;

/** Why a run ended: the strategy's reasons, or the user's (an abort, a wall-time cap). */
export type RunStopReason = StopReason | { reason: 'aborted' | 'wallTime' | 'allFailed'; message: string };

export interface EvolveOptions {
  onGeneration?: (progress: Progress) => void;
  /** Aborting stops after the generation in flight. */
  signal?: AbortSignal;
  /**
   * A cap on the run's wall time (s, its `stats.wallSeconds`): no generation begins after it
   * (competing starts included: the pick is then among those begun), and the run ends as one
   * whose budget is spent (with its final pick). Where it stops depends
   * on the machine, so a capped run is reproduced by the generation count it reached, not by the cap.
   */
  maxWallSeconds?: number;
}

/** The strategy's configuration for these settings. */
export function esConfigFor(settings: Settings, spec: CharacterSpec, shape: NetworkShape, mirror = mirrorFor(settings, spec, shape)): EsConfig {
  const e = settings.evolution;
  const { lower, upper, scales: groupScales } = geneBounds(shape);
  // A tied gene is rewritten from its free image after every mutation: it is not mutated itself.
  const scales = mirror ? groupScales.map((s, g) => (isFree(mirror, g) ? s : 0)) : groupScales;
  return makeEsConfig({
    numDims: lower.length,
    populationSize: e.populationSize || spec.defaultPopulation,
    tournamentSize: e.tournamentSize,
    childrenPerParent: e.childrenPerParent,
    mutationProbability: e.mutationProbability,
    initialStepSize: e.initialStepSize,
    stepSizeBounds: [e.minStepSize, e.maxStepSize],
    stepSizeRule: e.stepSizeRule,
    restartAfter: e.restartAfter,
    maxGenerations: e.maxGenerations,
    stallWindow: e.stallWindow,
    geneScales: scales,
    geneBounds: { lower, upper },
  });
}

/** The assist's force at generation `g`, a fraction of the body weight: linear from `assist` to 0. */
export function assistAt(settings: Settings, g: number): number {
  const { assist, assistGenerations } = settings.evolution;
  return assist > 0 ? assist * Math.max(0, 1 - g / assistGenerations) : 0;
}

/**
 * The settings generation `g` is evaluated under: the disturbed trials only from `trialsFrom`
 * on (before, the nominal episode alone), the symmetry weight only from `symmetryFrom` on.
 */
export function evaluationSettingsAt(settings: Settings, g: number): Settings {
  const e = settings.evolution;
  let at = settings;
  if (e.trials > 1 && g < e.trialsFrom) at = { ...at, evolution: { ...e, trials: 1 } };
  if (settings.fitness.symmetry > 0 && g < e.symmetryFrom) at = { ...at, fitness: { ...at.fitness, symmetry: 0 } };
  return at;
}

/**
 * What generation `g` is evaluated under beyond its settings: the assist, and the series of
 * disturbed starts (a fresh one every `trialsResample` generations once the trials count; 0,
 * the fixed series, otherwise).
 */
export function conditionsAt(settings: Settings, g: number): Conditions {
  const every = settings.evolution.trialsResample;
  const resample = every > 0 && evaluationSettingsAt(settings, g).evolution.trials > 1;
  return { assist: assistAt(settings, g), trialSeries: resample ? 1 + Math.floor(g / every) : 0 };
}

/** Whether generations `a` and `b` are evaluated alike: the same trials, symmetry weight, assist and series of starts. */
function evaluatedAlike(settings: Settings, a: number, b: number): boolean {
  const [x, y] = [conditionsAt(settings, a), conditionsAt(settings, b)];
  const [sa, sb] = [evaluationSettingsAt(settings, a), evaluationSettingsAt(settings, b)];
  return x.assist === y.assist && x.trialSeries === y.trialSeries && sa.evolution.trials === sb.evolution.trials && sa.fitness.symmetry === sb.fitness.symmetry;
}

/**
 * The name of one of a start's random streams: start 0 draws the streams a single-start run
 * does, so that `starts` = 1 is the plain run and start 0 of several is that run too.
 */
function streamOf(name: 'init' | 'es', start: number): string {
  return start === 0 ? name : `${name}/${start}`;
}

/** The gene mirror of a mirror-symmetric controller (settings.controller.mirror), else undefined. */
export function mirrorFor(settings: Settings, spec: CharacterSpec, shape: NetworkShape): GeneMirror | undefined {
  const kind = settings.controller.mirror;
  if (kind === 'none') return undefined;
  const why = kind === 'swap' ? swapRefusal(shape.neurons) : undefined;
  if (why) throw new Error(`the swap mirror needs 0 or 4 CPG neurons (${why}); the antiphase mirror takes any`);
  return geneMirror(shape, ioMirror(spec, settings.controller.turnInput), kind);
}

/** The initial population of start `start`: oscillating center-crossing CPGs, or uniform random genes; tied for a mirrored controller. */
export function initialPopulation(settings: Settings, shape: NetworkShape, config: EsConfig, start = 0, mirror?: GeneMirror): Float32Array[] {
  const rng = createRng(settings.seed).fork(streamOf('init', start));
  const tie = mirror && ((g: Float32Array) => void mirrorGenome(mirror, g));
  if (settings.controller.init === 'random') {
    const { lower, upper } = geneBounds(shape);
    const population = randomPopulation(config.populationSize, config.numDims, lower, upper, rng);
    if (tie) population.forEach(tie);
    return population;
  }
  const accept = mirror && ((g: Float32Array) => alternates(mirror, g, { seconds: Math.max(10, 8 * settings.controller.cpgPeriod) }));
  return Array.from({ length: config.populationSize }, () => centerCrossingGenome(shape, rng, { targetPeriod: settings.controller.cpgPeriod, tie, accept }));
}

/** For `EvolutionRun.refusal`, whose runs evaluate nothing. */
const NO_EVALUATOR: Evaluator = {
  workers: 0,
  evaluate: () => Promise.reject(new Error('a run made only to be checked evaluates nothing')),
  close: () => Promise.resolve(),
};

/**
 * A run, one generation at a time, so a page can pause, step and resume it; `evolve` drives
 * one to its end. The state is plain data (`state`, `history`, `best`, `stats`).
 */
export class EvolutionRun {
  readonly shape: NetworkShape;
  /** The ties of a mirror-symmetric controller; undefined without one. */
  readonly mirror: GeneMirror | undefined;
  readonly config: EsConfig;
  state!: EsState;
  /** The leader: the best of the current series (of all time, without series). */
  best!: Best;
  readonly history: GenerationRecord[] = [];
  readonly hallOfFame: Leader[] = [];
  /** The final pick, once `validate` ran; void when the run goes on. */
  private pick: { best: Best; validation: Validation } | undefined;
  /** How the independent starts ended, once they were compared. */
  private startsRecord: Starts | undefined;
  private lastFailed = 0;
  /** Why the latest generation's first failed evaluation failed ('' when none did). */
  private lastFailure = '';

  private constructor(
    readonly settings: Settings,
    readonly spec: CharacterSpec,
    private readonly evaluator: Evaluator,
    /** Which of the independent starts this run is (0 for a single start, and for a resumed run). */
    readonly startIndex = 0,
    /** Shared by competing starts, so that the totals count every one of them; the wall time is the generations' and the final pick's, the strategy's own work included. */
    readonly stats = { evaluations: 0, physicsSteps: 0, wallSeconds: 0 },
  ) {
    if (spec.id !== settings.character) throw new Error(`settings are for '${settings.character}', the character given is '${spec.id}'`);
    this.shape = controllerShape(spec, settings.controller);
    this.mirror = mirrorFor(settings, spec, this.shape);
    mirroredJointInputs(spec, settings.fitness.symmetry); // refused here, not in every worker
    this.config = esConfigFor(settings, spec, this.shape, this.mirror);
  }

  /**
   * Creates and evaluates the initial population (generation 0). With `starts` > 1, evolves each
   * start in turn for `startsGenerations` (at most the run's generations, and then the run
   * cannot be resumed; reporting each generation to `options`) and returns the one whose leader
   * scores best, ties going to the earlier start. Evaluations are pure and each start draws from its own streams, so the pick
   * does not depend on the number of workers.
   */
  static async start(settings: Settings, spec: CharacterSpec, evaluator: Evaluator, options: EvolveOptions = {}): Promise<EvolutionRun> {
    const { starts, startsGenerations, maxGenerations } = settings.evolution;
    if (starts <= 1) return EvolutionRun.begin(settings, spec, evaluator, 0);
    const until = Math.min(startsGenerations, maxGenerations);
    const stats = { evaluations: 0, physicsSteps: 0, wallSeconds: 0 };
    const runs: EvolutionRun[] = [];
    // An abort or the wall-time cap ends the starts early, as it would the run: the pick is among the starts so far.
    const halted = () => !!options.signal?.aborted || stats.wallSeconds >= (options.maxWallSeconds ?? Infinity);
    for (let k = 0; k < starts && !halted(); k++) {
      const run = await EvolutionRun.begin(settings, spec, evaluator, k, stats);
      runs.push(run);
      options.onGeneration?.({ ...run.progress(), start: k });
      while (run.state.generation < until && run.stopReasons().length === 0 && !halted() && !run.allFailed) {
        const progress = await run.next(); // not inside `onGeneration?.(…)`, which would skip it
        options.onGeneration?.({ ...progress, start: k });
      }
      // Workers that cannot evaluate anything: the caller stops on it at once, not after every start.
      if (run.allFailed) return run;
    }
    const best = runs.map((r) => r.best.fitness);
    // A start whose every evaluation failed (NaN) loses to any that scored.
    let chosen = 0;
    for (let k = 1; k < runs.length; k++) if (best[k] > best[chosen] || (Number.isNaN(best[chosen]) && !Number.isNaN(best[k]))) chosen = k;
    // Stopped within the first start, nothing was compared: the run is that start alone (and a
    // record of one start is no record, which a run file refuses).
    if (runs.length > 1) runs[chosen].startsRecord = { best, chosen };
    return runs[chosen];
  }

  /**
   * Start `start`'s generation 0, alone: as it begins among competing starts, from its own
   * streams (the experiments redo a kept start's first generations to check today's code).
   */
  static async begin(settings: Settings, spec: CharacterSpec, evaluator: Evaluator, start: number, stats?: EvolutionRun['stats']): Promise<EvolutionRun> {
    const run = new EvolutionRun(settings, spec, evaluator, start, stats);
    await run.timed(async () => {
      const population = initialPopulation(settings, run.shape, run.config, start, run.mirror);
      const results = await run.evaluate(population, 0);
      run.state = initState(run.config, population, results.map((r) => r.fitness), createRng(settings.seed).fork(streamOf('es', start)));
      run.best = bestOf(population, results) ?? { genome: population[0], fitness: NaN, terms: results[0].terms };
      run.history.push({ generation: 0, best: run.state.bestFitness, mean: meanOf(results), sigma: run.state.stepSize });
    });
    return run;
  }

  /**
   * Why these settings make no run of `spec` (a mirror the CPG size cannot take, a weight with
   * nothing to score), or, given `saved`, why that run cannot go on; undefined where it can. The
   * checks of the constructor and of `resume`, for a caller to say before any worker starts.
   */
  static refusal(settings: Settings, spec: CharacterSpec, saved?: SavedRun): string | undefined {
    try {
      if (saved) EvolutionRun.resume(saved, spec, NO_EVALUATOR);
      else new EvolutionRun(settings, spec, NO_EVALUATOR);
      return undefined;
    } catch (err) {
      return err instanceof Error ? err.message : String(err);
    }
  }

  /**
   * Continues a saved run exactly where it stopped: the strategy's state carries its generator,
   * and evaluations are pure, so a resumed run ends as an uninterrupted one would.
   */
  static resume(saved: SavedRun, spec: CharacterSpec, evaluator: Evaluator): EvolutionRun {
    const run = new EvolutionRun(saved.settings, spec, evaluator);
    const { starts, startsGenerations } = saved.settings.evolution;
    if (starts > 1 && saved.state.generation < startsGenerations) {
      // The other starts are not in the file, and the straight run would compare them at startsGenerations.
      throw new Error(`the run ended at generation ${saved.state.generation}, while its ${starts} independent starts still competed (they are compared at generation ${startsGenerations}), so resumed it would not go on as it would have; run it anew with more generations than ${startsGenerations}`);
    }
    if (saved.state.population.length !== run.config.populationSize || saved.state.population[0].length !== run.config.numDims) {
      throw new Error(`the saved population does not fit these settings (${run.config.populationSize} genomes of ${run.config.numDims} genes expected)`);
    }
    run.state = saved.state;
    run.best = saved.best;
    run.hallOfFame.push(...(saved.hallOfFame ?? []));
    run.startsRecord = saved.starts;
    run.history.push(...saved.history);
    Object.assign(run.stats, saved.stats);
    return run;
  }

  /** How the independent starts ended, where the run began from several. */
  get starts(): Starts | undefined {
    return this.startsRecord;
  }

  /** Whether every evaluation of the latest generation failed. */
  get allFailed(): boolean {
    return this.lastFailed === this.config.populationSize;
  }

  /** A reason to stop where every evaluation of the latest generation failed (no generation can rank anything). */
  failedReasons(): RunStopReason[] {
    return this.allFailed ? [{ reason: 'allFailed', message: `every evaluation of generation ${this.state.generation} failed: ${this.lastFailure}` }] : [];
  }

  /** The strategy's reasons to stop now; empty while the run should go on. */
  stopReasons(): StopReason[] {
    return stop(this.config, this.state);
  }

  /** Runs one generation: ask, evaluate, tell. */
  async next(): Promise<Progress> {
    await this.timed(() => this.generation());
    return this.progress();
  }

  private async generation(): Promise<void> {
    const g = this.state.generation + 1;
    this.dropPick();
    if (!evaluatedAlike(this.settings, g, g - 1)) {
      // The test changed (the assist faded, the disturbed trials or the symmetry weight began,
      // or a fresh series of trials was drawn): the parents' scores were earned under other conditions than their
      // children meet.
      this.keepLeader(g - 1);
      const parents = this.state.population;
      const rescored = await this.evaluate(parents, g);
      this.state = rescoreParents(this.state, rescored.map((r) => r.fitness));
      this.best = bestOf(parents, rescored) ?? this.best;
    }
    const asked = ask(this.config, this.state);
    if (this.mirror) for (const child of asked.offspring) mirrorGenome(this.mirror, child);
    const results = await this.evaluate(asked.offspring, g);
    const told = tell(this.config, asked.state, asked.offspring, asked.parentIndex, results.map((r) => r.fitness));
    this.state = told.state;
    const challenger = bestOf(asked.offspring, results);
    if (challenger && !(challenger.fitness <= this.best.fitness)) this.best = challenger;
    this.history.push({ generation: told.metrics.generation, best: this.state.bestFitness, mean: told.metrics.mean, sigma: this.state.stepSize });
  }

  /** Runs `work`, adding its wall time to the run's: the evaluations and the strategy's own work alike. */
  private async timed<T>(work: () => Promise<T>): Promise<T> {
    const started = performance.now();
    try {
      return await work();
    } finally {
      this.stats.wallSeconds += (performance.now() - started) / 1000;
    }
  }

  /** Drops the final pick (its score no longer means what the run's do): the leader is the best again. */
  dropPick(): void {
    this.pick = undefined;
  }

  /** The run's best as it stands: the final pick once `validate` made one, else the leader. */
  get final(): Best {
    return this.pick?.best ?? this.best;
  }

  /** Where the run stands after its latest generation. */
  progress(): Progress {
    return { ...this.history[this.history.length - 1], ...this.stats, failed: this.lastFailed, bestSoFar: this.best };
  }

  result(stopReasons: RunStopReason[]): EvolutionResult {
    const { settings, shape, history, state, pick } = this;
    const picked = pick ? { leader: this.best, validation: pick.validation } : {};
    const starts = this.startsRecord ? { starts: this.startsRecord } : {};
    return { settings, model: this.spec.modelFingerprint, shape, history, best: this.final, ...picked, ...starts, hallOfFame: [...this.hallOfFame], stopReasons, stats: { ...this.stats }, state };
  }

  /**
   * The final pick (with `validationTrials` > 0): the leader of every series and the current
   * one, scored on held-out disturbed starts; the best of them becomes the run's best. Under
   * starts drawn afresh a leader's score swings from series to series, so the last series'
   * leader need not be the most robust (measured in EXPERIMENTS.md, session 5: with 40 starts
   * the pick was more robust on average, with 20 it was not). Call once the run has stopped.
   */
  async validate(): Promise<Validation | undefined> {
    const trials = this.settings.evolution.validationTrials;
    if (trials === 0 || this.pick) return this.pick?.validation;
    return this.timed(() => this.pickFinal(trials));
  }

  /** `validate`'s work, timed there. */
  private async pickFinal(trials: number): Promise<Validation | undefined> {
    const candidates = [...this.hallOfFame];
    if (!candidates.some((c) => sameGenome(c.genome, this.best.genome))) {
      candidates.push({ generation: this.state.generation, genome: this.best.genome, fitness: this.best.fitness });
    }
    const settings = { ...this.settings, evolution: { ...this.settings.evolution, trials: trials + 1 } };
    const results = await this.evaluateUnder(settings, candidates.map((c) => c.genome), { trialSeries: 'validation' });
    const chosen = bestIndex(results);
    if (chosen < 0) return undefined; // every evaluation failed: the leader stays
    const validation = { trials, candidates: candidates.map((c, i) => ({ generation: c.generation, fitness: c.fitness, validation: results[i].fitness })), chosen };
    this.pick = { best: { genome: candidates[chosen].genome, fitness: results[chosen].fitness, terms: results[chosen].terms }, validation };
    return validation;
  }

  /** Keeps the leader of the series that ended with generation `g`, when a validation will want it. */
  private keepLeader(g: number): void {
    if (this.settings.evolution.validationTrials === 0 || !Number.isFinite(this.best.fitness)) return;
    if (this.hallOfFame.some((c) => sameGenome(c.genome, this.best.genome))) return;
    this.hallOfFame.push({ generation: g, genome: this.best.genome, fitness: this.best.fitness });
  }

  /** Evaluates `genomes` under the conditions of generation `g`. */
  private evaluate(genomes: Float32Array[], g: number): Promise<Evaluation[]> {
    return this.evaluateUnder(evaluationSettingsAt(this.settings, g), genomes, conditionsAt(this.settings, g));
  }

  private async evaluateUnder(settings: Settings, genomes: Float32Array[], conditions: Conditions): Promise<Evaluation[]> {
    const results = await this.evaluator.evaluate(settings, genomes.map((genome, id) => ({ id, genome })), conditions);
    this.stats.evaluations += results.length;
    for (const r of results) this.stats.physicsSteps += r.steps;
    this.lastFailed = results.filter((r) => r.failed).length;
    this.lastFailure = results.find((r) => r.failed)?.failed ?? '';
    return results;
  }
}

/** Evolves a controller for `spec` (the character that `settings.character` names) until a stop reason holds. */
export async function evolve(settings: Settings, spec: CharacterSpec, evaluator: Evaluator, options: EvolveOptions = {}): Promise<EvolutionResult> {
  return continueRun(await EvolutionRun.start(settings, spec, evaluator, options), options);
}

/** Drives a started or resumed run until a stop reason holds. */
export async function continueRun(run: EvolutionRun, options: EvolveOptions = {}): Promise<EvolutionResult> {
  options.onGeneration?.(run.progress());
  const cap = options.maxWallSeconds ?? Infinity;
  const overCap = (): RunStopReason[] =>
    run.stats.wallSeconds >= cap ? [{ reason: 'wallTime', message: `wall-time cap of ${(cap / 60).toPrecision(3)} min reached (${run.stats.wallSeconds.toFixed(0)} s)` }] : [];
  const reasonsNow = (): RunStopReason[] => [...run.stopReasons(), ...overCap(), ...run.failedReasons()];
  let reasons = reasonsNow();
  while (reasons.length === 0 && !options.signal?.aborted) {
    // Not `onGeneration?.(await run.next())`: optional chaining would skip the generation itself.
    const progress = await run.next();
    options.onGeneration?.(progress);
    reasons = reasonsNow();
  }
  if (options.signal?.aborted) reasons = [...reasons, { reason: 'aborted', message: 'stopped by the user' }];
  else if (!run.allFailed) await run.validate();
  return run.result(reasons);
}

function bestOf(genomes: Float32Array[], results: Evaluation[]): Best | undefined {
  const at = bestIndex(results);
  return at < 0 ? undefined : { genome: genomes[at], fitness: results[at].fitness, terms: results[at].terms };
}

/** The first of the highest finite fitnesses, −1 when none is finite. */
function bestIndex(results: Evaluation[]): number {
  let at = -1;
  for (let i = 0; i < results.length; i++) {
    const f = results[i].fitness;
    if (Number.isFinite(f) && (at < 0 || f > results[at].fitness)) at = i;
  }
  return at;
}

function sameGenome(a: Float32Array, b: Float32Array): boolean {
  return a === b || (a.length === b.length && a.every((x, i) => Object.is(x, b[i])));
}

function meanOf(results: Evaluation[]): number {
  const finite = results.map((r) => r.fitness).filter(Number.isFinite);
  return finite.length ? finite.reduce((a, b) => a + b, 0) / finite.length : NaN;
}
