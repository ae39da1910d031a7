/** Helpers that build an initial population (the caller evaluates it before `initState`). */
import type { Rng } from '../random.ts';
import { expand } from './config.ts';

/** `populationSize` genomes with every gene uniform in [lower, upper] (after float32 rounding). */
export function randomPopulation(
  populationSize: number,
  numDims: number,
  lower: number | ArrayLike<number>,
  upper: number | ArrayLike<number>,
  rng: Rng,
): Float32Array[] {
  const lo = expand(lower, numDims);
  const hi = expand(upper, numDims);
  if (!lo || !hi) throw new RangeError(`randomPopulation: bounds must be numbers or have numDims = ${numDims} entries`);
  return Array.from({ length: populationSize }, () => {
    const g = new Float32Array(numDims);
    for (let i = 0; i < numDims; i++) g[i] = rng.uniform(lo[i], hi[i]); // stored as float32
    return g;
  });
}

/**
 * `populationSize` genomes around a hand-made `center` (e.g. a network whose CPG oscillates
 * from the start, as in the paper): the first is the center itself, the others add N(0, spread²)
 * to every gene, so the search starts near a working controller without losing it.
 */
export function populationAround(
  center: ArrayLike<number>,
  populationSize: number,
  spread: number | ArrayLike<number>,
  rng: Rng,
): Float32Array[] {
  const n = center.length;
  const s = expand(spread, n);
  if (!s) throw new RangeError(`populationAround: spread must be a number or have ${n} entries`);
  return Array.from({ length: populationSize }, (_, k) => {
    const g = Float32Array.from(center);
    if (k > 0) for (let i = 0; i < n; i++) g[i] += s[i] * rng.normal();
    return g;
  });
}
