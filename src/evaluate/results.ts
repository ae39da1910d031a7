/** Turning batch results back into evaluations keyed by individual. */
import { emptyTerms } from '../core/fitness.ts';
import type { BatchResult } from './protocol.ts';
import type { Evaluation, Individual } from './types.ts';

/** Evaluations in the order of `individuals`; any individual without a result is marked failed. */
export function collect(individuals: readonly Individual[], results: readonly BatchResult[], failures: ReadonlyMap<number, string>): Evaluation[] {
  const byId = new Map<number, Evaluation>();
  for (const r of results) {
    for (let i = 0; i < r.ids.length; i++) byId.set(r.ids[i], { id: r.ids[i], fitness: r.fitness[i], terms: r.terms[i], steps: r.steps[i] });
  }
  return individuals.map((ind) => byId.get(ind.id) ?? failed(ind.id, failures.get(ind.id) ?? 'no result'));
}

export function failed(id: number, reason: string): Evaluation {
  return { id, fitness: NaN, terms: emptyTerms(), steps: 0, failed: reason };
}
