/**
 * What crosses to a worker and back: plain data only. Genomes travel concatenated in one
 * Float32Array, transferred rather than copied.
 */
import type { FitnessTerms } from '../core/fitness.ts';
import type { Settings } from '../core/settings.ts';
import type { Conditions, Individual, TrialSeries } from './types.ts';

export interface BatchRequest {
  settings: Settings;
  ids: Int32Array;
  /** ids.length genomes of equal length, back to back. */
  genes: Float32Array;
  /** Upward force on the head, as a fraction of the body weight (the fading assist); 0 = none. */
  assist: number;
  /** Series of the trials' disturbed starts (0 = the fixed one). */
  trialSeries: TrialSeries;
  /** Per individual, the terms of its nominal episode where they are known (`Individual.nominal`); absent when none are. */
  nominal?: (FitnessTerms | null)[];
}

export interface BatchResult {
  ids: Int32Array;
  fitness: Float64Array;
  terms: FitnessTerms[];
  /** Physics steps simulated per individual, over all its trials. */
  steps: Float64Array;
  /** Seconds the worker spent evaluating the batch (its own clock): a pool's busy time, beside its wall time. */
  seconds: number;
}

export function packBatch(settings: Settings, individuals: readonly Individual[], { assist = 0, trialSeries = 0 }: Conditions = {}): BatchRequest {
  const n = individuals.length;
  const len = n ? individuals[0].genome.length : 0;
  const genes = new Float32Array(n * len);
  const ids = new Int32Array(n);
  individuals.forEach((ind, i) => {
    if (ind.genome.length !== len) throw new Error(`individual ${ind.id} has ${ind.genome.length} genes; the batch has ${len}`);
    ids[i] = ind.id;
    genes.set(ind.genome, i * len);
  });
  const known = individuals.some((ind) => ind.nominal);
  return { settings, ids, genes, assist, trialSeries, ...(known ? { nominal: individuals.map((ind) => ind.nominal ?? null) } : {}) };
}

/** Splits `items` into at most `count` nearly equal batches. */
export function splitBatches<T>(items: readonly T[], count: number): T[][] {
  // Strided, not contiguous: neighbours in a population are siblings of one parent and cost
  // alike (all fall early, or all walk the whole episode), so contiguous batches would finish
  // at very different times and leave workers idle at the end of a generation.
  const n = Math.max(1, Math.min(count, items.length));
  const batches: T[][] = Array.from({ length: n }, () => []);
  items.forEach((item, i) => batches[i % n].push(item));
  return batches.filter((b) => b.length > 0);
}

/**
 * Splits `items` into batches that shrink as the queue drains (guided self-scheduling,
 * Polychronopoulos and Kuck 1987): each takes ⌈remaining ÷ (2 × workers)⌉ items, so the
 * first batches are big, and a generation costs few messages (a message and its reply cost a
 * worker about 1 ms: 100 individuals go to 2 workers in 14 batches, not 64), and the last are
 * single individuals, so the workers finish nearly together. Siblings of one parent cost alike
 * (all fall early, or all walk the whole episode), and a population holds them side by side:
 * each batch takes items spread over the whole population.
 */
export function guidedBatches<T>(items: readonly T[], workers: number): T[][] {
  const order = spreadOrder(items.length);
  const batches: T[][] = [];
  for (let at = 0; at < order.length; ) {
    const size = Math.ceil((order.length - at) / (2 * Math.max(1, workers)));
    batches.push(order.slice(at, at + size).map((i) => items[i]));
    at += size;
  }
  return batches;
}

/** The indices 0 … n − 1 by the fractional part of i ÷ φ: any run of them is spread evenly over 0 … n − 1. */
function spreadOrder(n: number): number[] {
  const frac = (i: number) => (i * 0.6180339887498949) % 1;
  return Array.from({ length: n }, (_, i) => i).sort((a, b) => frac(a) - frac(b));
}
