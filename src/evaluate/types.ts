/**
 * The `Evaluator` interface: a batch of genomes in, fitness terms keyed by individual out.
 * Implementations: inline (this thread), Node worker threads, browser Web Workers; a later one
 * could hand batches to other machines unchanged. Results never depend on which worker ran
 * which individual, nor on arrival order.
 */
import type { FitnessTerms } from '../core/fitness.ts';
import type { Settings } from '../core/settings.ts';
import type { TrialSeries } from '../sim/episode.ts';

export type { TrialSeries };

export interface Individual {
  /** Caller's key; results carry it back. */
  id: number;
  genome: Float32Array;
  /**
   * The terms of its nominal episode under the same settings and assist, from an earlier
   * evaluation (nominal-cache.ts): that episode is not simulated again.
   */
  nominal?: FitnessTerms;
}

export interface Evaluation {
  id: number;
  /** NaN when the evaluation failed: the strategy ranks it last. */
  fitness: number;
  terms: FitnessTerms;
  /** Physics steps simulated for it, over all its trials (terms.physicsSteps counts the nominal episode's). */
  steps: number;
  /** Why the evaluation failed (worker crash, deadline, exception), when it did. */
  failed?: string;
}

/** What an evaluation is run under beyond the settings: it changes as a run goes on. */
export interface Conditions {
  /** An upward force on the head, a fraction of the body weight (the fading assist); 0 = none. */
  assist?: number;
  /** Which series of disturbed starts the trials use (0 = the fixed one). */
  trialSeries?: TrialSeries;
}

/**
 * Most worker threads a pool is asked for, in the page and the CLI: each holds its own MuJoCo,
 * about 100 MB, and more workers than hardware threads only slow a run down.
 */
export const MAX_WORKERS = 64;

export interface Evaluator {
  /** Threads doing the work (0 for inline). */
  readonly workers: number;
  /**
   * Evaluates every individual; resolves in the order given, whatever order work finished in.
   */
  evaluate(settings: Settings, individuals: readonly Individual[], conditions?: Conditions): Promise<Evaluation[]>;
  /** Stops the workers; the evaluator cannot be used afterwards. A second call does nothing. */
  close(): Promise<void>;
}
