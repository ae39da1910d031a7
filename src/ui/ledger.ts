/**
 * What lets the page change fitness settings in the middle of a run. `TermsLedger` wraps the
 * real evaluator: it evaluates under the session's current evaluation settings (whatever the
 * run was started with) and remembers the terms of every genome, so a change of s_max or of
 * the fall cost can re-score the population from its terms without simulating again.
 */
import type { EsState } from '../core/es/index.ts';
import { score, type FitnessTerms, type ScoreWeights } from '../core/fitness.ts';
import type { Settings } from '../core/settings.ts';
import { genomeKey } from '../evaluate/nominal-cache.ts';
import type { Conditions, Evaluation, Evaluator, Individual } from '../evaluate/types.ts';

/** Settings whose change `score` can apply from the terms alone. */
export const RESCORABLE: ReadonlySet<string> = new Set(['max-steps', 'fall-factor']);

export interface BatchReport {
  evaluations: number;
  failed: number;
  /** Why the first failed individual failed ('' if none did). */
  failure: string;
  seconds: number;
}

export class TermsLedger implements Evaluator {
  private readonly terms = new Map<string, FitnessTerms>();
  /** The latest `evaluate` call, for the HUD and for stopping when every evaluation fails. */
  last: BatchReport = { evaluations: 0, failed: 0, failure: '', seconds: 0 };

  constructor(
    private readonly inner: Evaluator,
    /** What every score of the run means; replaced when the user changes an episode setting. */
    public settings: Settings,
  ) {}

  get workers(): number {
    return this.inner.workers;
  }

  /**
   * Evaluates under the session's settings, with the run's trial count and symmetry weight of
   * this generation (`evaluationSettingsAt`: the disturbed trials or the weight may not have
   * begun; the page has no control for the weight) and its conditions.
   */
  async evaluate(runSettings: Settings, individuals: readonly Individual[], conditions?: Conditions): Promise<Evaluation[]> {
    const started = performance.now();
    const { trials } = runSettings.evolution;
    const { symmetry } = runSettings.fitness;
    const own = this.settings;
    const settings = trials === own.evolution.trials && symmetry === own.fitness.symmetry ? own : { ...own, fitness: { ...own.fitness, symmetry }, evolution: { ...own.evolution, trials } };
    const results = await this.inner.evaluate(settings, individuals, conditions);
    let failed = 0;
    let failure = '';
    results.forEach((r, i) => {
      if (r.failed) {
        failed++;
        failure ||= r.failed;
      } else {
        this.terms.set(genomeKey(individuals[i].genome), r.terms);
      }
    });
    this.last = { evaluations: results.length, failed, failure, seconds: (performance.now() - started) / 1000 };
    return results;
  }

  termsOf(genome: Float32Array): FitnessTerms | undefined {
    return this.terms.get(genomeKey(genome));
  }

  /** Forgets every genome but those given (the population), so memory stays bounded. */
  keepOnly(genomes: readonly Float32Array[]): void {
    const keep = new Set(genomes.map(genomeKey));
    for (const key of this.terms.keys()) if (!keep.has(key)) this.terms.delete(key);
  }

  close(): Promise<void> {
    return this.inner.close();
  }
}

/** Fitness of `genome` under `weights` from its recorded terms; -Infinity when it has none (it failed). */
export function rescored(ledger: TermsLedger, genome: Float32Array, weights: ScoreWeights): number {
  const terms = ledger.termsOf(genome);
  return terms ? score(terms, weights) : -Infinity;
}

/**
 * The strategy's state with new fitness values for its population: re-sorted best first, the
 * best-so-far replaced by the new best (old and new scores do not compare).
 */
export function withFitness(state: EsState, fitness: ArrayLike<number>): EsState {
  const f = Float64Array.from(fitness, (v) => (Number.isFinite(v) ? v : -Infinity));
  const order = Array.from(f.keys()).sort((a, b) => (f[a] !== f[b] ? (f[a] > f[b] ? -1 : 1) : a - b));
  const population = order.map((i) => state.population[i]);
  const sorted = Float64Array.from(order, (i) => f[i]);
  const best = sorted[0];
  return {
    ...state,
    population,
    fitness: sorted,
    bestGenome: best > -Infinity ? population[0] : null,
    bestFitness: best,
    bestHistory: [...state.bestHistory.slice(0, -1), best],
  };
}
