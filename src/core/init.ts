/**
 * Initial genomes. The default follows paper §4.1 and its ref. [3]: center-crossing CPGs that
 * are verified to oscillate before evolution starts, their period scaled to a target step
 * period. (Random initialisation, for the paper's ablation, is `randomPopulation` in es/.)
 * Table 1's "non-random with oscillating CPGs" is read as: the CPG weights are drawn at random
 * and kept only if they oscillate; the biases follow from them; input and output weights are
 * drawn small (±0.5, ±2).
 *
 * The period is measured at τ = 1 s with a step of 0.02 s and scaled through τ, then checked at
 * `dt` (0.005 s). Episodes integrate at the physics step (0.01 s), where forward Euler's error
 * spreads the periods: for a target of 0.8 s, 1950 initial genomes of the three characters
 * (3 seeds, default settings, session 53) ran at 0.57–1.21 s (median 0.82) at 0.01 s, against
 * 0.60–0.95 s at 0.005 s; all of them oscillated at both. Checking at 0.01 s would change which
 * draws are kept, so every recorded run; left so.
 */
import { centerCrossingBiases, geneLayout, GENE_LIMITS, measureOscillation, type NetworkShape } from './network.ts';
import * as dm from './detmath.ts';

/** The part of the seeded generator that initialisation needs. */
export interface Uniform {
  /** Uniform in [0, 1). */
  next(): number;
}

export interface InitOptions {
  /** Period (s) the CPG should have on its own; the body's natural step period is a good choice. */
  targetPeriod: number;
  /** Largest |input weight| at the start: small, so the sensors modulate rather than stop the rhythm. */
  inputWeightScale?: number;
  /**
   * Attempts per genome before giving up. A tied swap-mirrored biped CPG whose legs alternate
   * takes about 30 (1 in 30 draws passes), so at 200 one genome in about 800 ran out and a run
   * of three starts (300 genomes) failed at its start about one time in four (session 36).
   * An attempt costs about 2 ms, so the default gives up only on a CPG that cannot be found.
   */
  maxAttempts?: number;
  dt?: number;
  /** Ties the genes of a drawn genome in place (a mirror-symmetric controller, mirror.ts) before it is tested. */
  tie?: (genome: Float32Array) => void;
  /** A further test an oscillating genome must pass (a mirrored CPG's legs alternate). */
  accept?: (genome: Float32Array) => boolean;
}

const uniform = (rng: Uniform, lo: number, hi: number) => lo + (hi - lo) * rng.next();

/**
 * A genome whose CPG oscillates on its own with period `targetPeriod` (N > 0), or, for N = 0,
 * small random reflex weights. Throws when no oscillating CPG is found in `maxAttempts`.
 */
export function centerCrossingGenome(shape: NetworkShape, rng: Uniform, options: InitOptions): Float32Array {
  const { targetPeriod, inputWeightScale = 0.5, maxAttempts = 10_000, dt = 0.005, tie, accept } = options;
  const layout = geneLayout(shape);
  const n = shape.neurons;
  const wMax = 10;
  for (let attempt = 0; attempt < maxAttempts; attempt++) {
    const g = new Float32Array(layout.size);
    // Self-excitation makes each neuron bistable; mixed cross-coupling then chases it around.
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) g[layout.weights.offset + i * n + j] = i === j ? uniform(rng, 4, wMax) : uniform(rng, -wMax, wMax);
    }
    tie?.(g); // before the biases, which then come out tied as well
    const theta = centerCrossingBiases(g.subarray(layout.weights.offset, layout.weights.offset + n * n), n);
    g.set(theta, layout.biases.offset);
    g.fill(0, layout.logTau.offset, layout.logTau.offset + n); // τ = 1 s while measuring
    for (let k = 0; k < layout.inputWeights.length; k++) g[layout.inputWeights.offset + k] = uniform(rng, -inputWeightScale, inputWeightScale);
    for (let k = 0; k < layout.outputWeights.length; k++) g[layout.outputWeights.offset + k] = uniform(rng, -2, 2);
    tie?.(g);
    if (n === 0) return fround(g);

    const unitTau = measureOscillation(shape, g, { dt: 0.02, seconds: 120 });
    if (!unitTau.oscillates) continue;
    // The dynamics are homogeneous in τ: scaling every τ by k scales the period by k.
    const tau = targetPeriod / unitTau.period;
    if (tau < GENE_LIMITS.tau.min || tau > GENE_LIMITS.tau.max) continue;
    g.fill(dm.log(tau), layout.logTau.offset, layout.logTau.offset + n);
    const scaled = fround(g);
    const seconds = Math.max(10, 8 * targetPeriod);
    if (measureOscillation(shape, scaled, { dt, seconds }).oscillates && (accept?.(scaled) ?? true)) return scaled;
  }
  throw new Error(`no oscillating ${n}-neuron CPG found in ${maxAttempts} attempts (target period ${targetPeriod} s)`);
}

function fround(g: Float32Array): Float32Array {
  // A Float32Array already holds float32 values; the copy keeps callers from sharing buffers.
  return new Float32Array(g);
}
