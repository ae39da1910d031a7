/**
 * The nominal episodes an evaluator has already run, so that it does not run one again. An
 * episode is a pure function of the genome, the settings and the start, and the nominal start
 * is always the same: when the disturbed starts are drawn afresh (`trialsResample`), the parents
 * are scored anew on them, and their nominal episodes, the same bits as when they were born,
 * need not be simulated again (a tenth of a biped run's physics steps under its swap-mirror
 * recipe). A hit gives exactly the terms a run would give, so results do not change, only the
 * steps simulated.
 *
 * It lives in the pools, below the page's terms ledger, so that it is keyed by the settings an
 * episode actually ran under (the page's, when they changed mid-run).
 */
import type { FitnessTerms } from '../core/fitness.ts';
import type { Settings } from '../core/settings.ts';
import type { Conditions, Evaluation, Individual } from './types.ts';

/** A genome's exact bits as a string: the same genes, the same key, whichever array holds them. */
export function genomeKey(genome: Float32Array): string {
  const words = new Uint16Array(genome.buffer, genome.byteOffset, genome.length * 2);
  let key = '';
  for (let i = 0; i < words.length; i += 4096) key += String.fromCharCode(...words.subarray(i, i + 4096));
  return key;
}

/**
 * What a nominal episode depends on: every setting but the evolution's (which shape only the
 * disturbed starts and the search), and the assist.
 */
function episodeKey(settings: Settings, { assist = 0 }: Conditions): string {
  const { character, controller, episode, fitness } = settings;
  return JSON.stringify([character, controller, episode, fitness, assist]);
}

export class NominalCache {
  /** By episode key and genome key; in order of last use, so the oldest is dropped first. */
  private readonly entries = new Map<string, FitnessTerms>();

  /**
   * `capacity`: far above what a run asks again (its population, and the children of the few
   * generations since the starts were last drawn), far below what would matter in memory.
   */
  constructor(private readonly capacity = 4096) {}

  get size(): number {
    return this.entries.size;
  }

  /**
   * Evaluates `individuals` through `evaluate`, each given the terms of its nominal episode
   * where they are known (`Individual.nominal`), and keeps the nominal terms of every
   * evaluation that did not fail.
   */
  async evaluate(settings: Settings, individuals: readonly Individual[], conditions: Conditions, evaluate: (hinted: Individual[]) => Promise<Evaluation[]>): Promise<Evaluation[]> {
    const episode = episodeKey(settings, conditions);
    const keys = individuals.map((ind) => episode + '\0' + genomeKey(ind.genome));
    const hinted = individuals.map((ind, i) => {
      const terms = this.entries.get(keys[i]);
      if (!terms) return ind;
      this.keep(keys[i], terms);
      return { ...ind, nominal: terms };
    });
    const evaluations = await evaluate(hinted);
    evaluations.forEach((e, i) => e.failed || this.keep(keys[i], e.terms));
    for (const key of this.entries.keys()) {
      if (this.entries.size <= this.capacity) break;
      this.entries.delete(key);
    }
    return evaluations;
  }

  /** Stores `terms` under `key` as the most recently used. */
  private keep(key: string, terms: FitnessTerms): void {
    this.entries.delete(key);
    this.entries.set(key, terms);
  }
}
