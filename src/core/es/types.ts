/**
 * Shared types of the evolution strategies: static configuration, explicit state, the
 * ask/tell results and the `Strategy` interface another optimiser (e.g. CMA-ES) can implement.
 */
import type { Rng, RngState } from '../random.ts';

/** Static configuration of the paper's strategy (Table 1). Build one with `makeEsConfig`. */
export interface EsConfig {
  /** μ: parents kept each generation; also λ, the offspring per generation. */
  populationSize: number;
  /** Genes per genome. */
  numDims: number;
  /** Individuals drawn (with replacement) per tournament. @default 5 */
  tournamentSize: number;
  /** Children of each tournament winner. @default 2 */
  childrenPerParent: number;
  /** Probability that a gene mutates. @default 0.1 */
  mutationProbability: number;
  /** σ0, the step size at the start and after a restart. @default 0.1 */
  initialStepSize: number;
  /** [min, max] of σ in 'bounded' mode. @default [0.05, 1.0] */
  stepSizeBounds: [number, number];
  /** Success rate the 1/5 rule aims at. @default 0.2 */
  successTarget: number;
  /** c in (0, 1): σ ← σ/c above the target success rate, σ ← σ·c below it. @default 0.85 */
  adaptFactor: number;
  /**
   * 'bounded': the 1/5 rule, then σ clamped to `stepSizeBounds`. 'paper': the literal rule,
   * σ only kept in [1e-12, ∞). On a plateau (no child beats its parent) the literal rule
   * shrinks σ every generation: measured 0.1 → 0.0002 in ~35 generations, after which the
   * population froze; a floor of 0.05 fixed it. @default 'bounded'
   */
  stepSizeRule: 'bounded' | 'paper';
  /** Generations without a new best after which σ is reset to σ0; 0 = never. @default 25 */
  restartAfter: number;
  /** Per-gene multipliers of σ (length numDims, each ≥ 0). @default all 1 */
  geneScales?: ArrayLike<number>;
  /** Genes are clamped to [lower, upper] (a number applies to every gene). @default none */
  geneBounds?: { lower: number | ArrayLike<number>; upper: number | ArrayLike<number> };
  /** Generations per window of the running mean used by the `stalled` stop reason. @default 20 */
  stallWindow: number;
  /**
   * The run counts as stalled when the running mean of the best fitness over the last window
   * rose by less than this fraction of its magnitude compared with the window before. @default 1e-3
   */
  stallTolerance: number;
  /** Generation cap for the `maxGenerations` stop reason. @default 500 */
  maxGenerations: number;
}

/**
 * Everything that changes during a run, as plain data (see `esStateToJSON`). Genomes are
 * never modified in place once in a state, so states may share them.
 */
export interface EsState {
  /** Generations told so far (0 right after init). */
  generation: number;
  /** μ genomes, sorted by fitness, best first. */
  population: Float32Array[];
  /** Fitness of `population`; failed evaluations are stored as -Infinity. */
  fitness: Float64Array;
  /** σ, the current mutation step size. */
  stepSize: number;
  /** Generator state for the next `ask`. */
  rng: RngState;
  /** Best genome seen so far, or null while no evaluation has had a finite fitness. */
  bestGenome: Float32Array | null;
  /** Fitness of `bestGenome` (-Infinity while there is none); never decreases. */
  bestFitness: number;
  /** Generations since `bestFitness` last rose. */
  generationsSinceImprovement: number;
  /** `bestFitness` after init and after every generation (length generation + 1). */
  bestHistory: number[];
  /** Fitness evaluations told so far, the initial population included. */
  evaluations: number;
}

/** What `ask` proposes: genomes to evaluate, and the state to pass to `tell`. */
export interface EsAsk {
  offspring: Float32Array[];
  /** Index in `state.population` of each child's parent. */
  parentIndex: Int32Array;
  /** The state after drawing (the generator has advanced). Pass this one to `tell`. */
  state: EsState;
}

export interface EsMetrics {
  /** Generation just completed (1 after the first tell). */
  generation: number;
  /** Best fitness so far. */
  best: number;
  /** Mean of the finite fitness values of the new population (NaN if none). */
  mean: number;
  /** σ for the next generation. */
  stepSize: number;
  /** Fraction of the children that beat their parent. */
  successRate: number;
  /** Whether σ was reset to σ0 because the best had not improved for `restartAfter` generations. */
  restarted: boolean;
}

export type StopReasonKey = 'maxGenerations' | 'stalled' | 'stepSize';

/** One termination criterion that holds, like an entry of pycma's `stop()`. */
export interface StopReason {
  reason: StopReasonKey;
  message: string;
}

/**
 * The ask/tell face every strategy offers. The configuration is static, the state an explicit
 * value; `init` takes an already-evaluated initial population (the caller builds it, e.g.
 * oscillating CPGs) and a generator whose stream the strategy takes over.
 */
export interface Strategy<Config, State, Ask extends { offspring: Float32Array[]; state: State }, Metrics> {
  readonly name: string;
  init(config: Config, population: Float32Array[], fitness: ArrayLike<number>, rng: Rng): State;
  ask(config: Config, state: State): Ask;
  tell(config: Config, state: State, asked: Ask, fitness: ArrayLike<number>): { state: State; metrics: Metrics };
  stop(config: Config, state: State): StopReason[];
}
