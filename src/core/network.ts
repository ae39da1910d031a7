/**
 * The controller of paper §4.1: sensor inputs → a CPG layer → one tanh output per actuator.
 *
 * The CPG is a continuous-time recurrent neural network (Beer's CTRNN, the Wilson–Cowan-style
 * rate model the paper cites) of N fully interconnected neurons:
 *
 *   τ_i dy_i/dt = −y_i + Σ_j W_ij σ(y_j + θ_j) + Σ_k U_ik in_k,      σ(x) = 1 / (1 + e^−x)
 *   out_m = tanh(Σ_i V_mi σ(y_i + θ_i) + b_m)
 *
 * integrated by forward Euler with the physics time step. With N = 0 ("reflexes only") the
 * inputs drive the outputs directly: out_m = tanh(Σ_k U_mk in_k + b_m). With `reflexes`
 * (N > 0, beyond the paper) the outputs also get the inputs directly, the union of the
 * paper's two controllers: out_m = tanh(Σ_i V_mi σ(y_i + θ_i) + Σ_k R_mk in_k + b_m), so a
 * sensor can act on a motor within one step (balance) while the CPG keeps the rhythm.
 * With `reflexGate` as well, each output has two reflex rows, one for its leg on the ground
 * (stance) and one in the air (swing or flight), switched by that leg's foot contact
 * (`Network.stance`): a linear reflex cannot change a velocity's effect on touchdown, as
 * foot placement in the air and righting the body in stance need (Raibert's hopper).
 *
 * Genes are the parameters in physical units except the time constants, kept as ln τ so that
 * one mutation step size suits every τ. Layout (N > 0): W (N×N, row i = into neuron i), θ (N),
 * ln τ (N), U (N×inputs), V (outputs×N), b (outputs), then R (outputs×inputs) with reflexes,
 * the stance reflexes with the gate, and then the swing reflexes S (outputs×inputs).
 * Layout (N = 0): U (outputs×inputs), b.
 */

import * as dm from './detmath.ts';
import type { MirrorKind } from './mirror.ts';

export type CpgSize = 0 | 2 | 3 | 4;
export const CPG_SIZES: readonly CpgSize[] = [0, 2, 3, 4];

export interface NetworkShape {
  inputs: number;
  outputs: number;
  neurons: CpgSize;
  /** Direct input → output weights beside the CPG (N > 0 only; N = 0 is reflexes alone). */
  reflexes?: boolean;
  /** Separate reflex weights in stance and in swing, switched per output by `Network.stance` (with reflexes only). */
  reflexGate?: boolean;
}

/** Where each parameter group lives in the genome. */
export interface GeneLayout {
  weights: GeneRange;
  biases: GeneRange;
  logTau: GeneRange;
  inputWeights: GeneRange;
  outputWeights: GeneRange;
  outputBiases: GeneRange;
  /** Empty unless `shape.reflexes` (and N > 0). */
  reflexWeights: GeneRange;
  /** The reflexes of an output whose leg is in the air; empty unless `shape.reflexGate` (and reflexes). */
  swingReflexWeights: GeneRange;
  size: number;
}
export interface GeneRange {
  offset: number;
  length: number;
}

export function geneLayout({ inputs, outputs, neurons: n, reflexes = false, reflexGate = false }: NetworkShape): GeneLayout {
  let offset = 0;
  const take = (length: number): GeneRange => {
    const range = { offset, length };
    offset += length;
    return range;
  };
  const weights = take(n * n);
  const biases = take(n);
  const logTau = take(n);
  const inputWeights = take(n > 0 ? n * inputs : outputs * inputs);
  const outputWeights = take(n * outputs);
  const outputBiases = take(outputs);
  const reflexWeights = take(reflexes && n > 0 ? outputs * inputs : 0);
  const swingReflexWeights = take(reflexGate && reflexWeights.length > 0 ? outputs * inputs : 0);
  return { weights, biases, logTau, inputWeights, outputWeights, outputBiases, reflexWeights, swingReflexWeights, size: offset };
}

export function parameterCount(shape: NetworkShape): number {
  return geneLayout(shape).size;
}

/** Bounds and mutation scales per parameter group (physical units; τ in seconds). */
export const GENE_LIMITS = {
  weight: { bound: 16, scale: 2 },
  bias: { bound: 32, scale: 2 },
  /** τ from 50 ms (≥ 5 physics steps of 10 ms, so forward Euler stays accurate) to 2 s. */
  tau: { min: 0.05, max: 2, logScale: 0.3 },
  inputWeight: { bound: 8, scale: 1 },
  outputWeight: { bound: 8, scale: 1 },
  outputBias: { bound: 4, scale: 0.5 },
} as const;

/** Per-gene lower/upper bounds and mutation scales for the evolution strategy. */
export function geneBounds(shape: NetworkShape): { lower: Float32Array; upper: Float32Array; scales: Float32Array } {
  const layout = geneLayout(shape);
  const lower = new Float32Array(layout.size);
  const upper = new Float32Array(layout.size);
  const scales = new Float32Array(layout.size);
  const fill = (r: GeneRange, lo: number, hi: number, scale: number) => {
    lower.fill(lo, r.offset, r.offset + r.length);
    upper.fill(hi, r.offset, r.offset + r.length);
    scales.fill(scale, r.offset, r.offset + r.length);
  };
  const L = GENE_LIMITS;
  fill(layout.weights, -L.weight.bound, L.weight.bound, L.weight.scale);
  fill(layout.biases, -L.bias.bound, L.bias.bound, L.bias.scale);
  fill(layout.logTau, dm.log(L.tau.min), dm.log(L.tau.max), L.tau.logScale);
  fill(layout.inputWeights, -L.inputWeight.bound, L.inputWeight.bound, L.inputWeight.scale);
  fill(layout.outputWeights, -L.outputWeight.bound, L.outputWeight.bound, L.outputWeight.scale);
  fill(layout.outputBiases, -L.outputBias.bound, L.outputBias.bound, L.outputBias.scale);
  fill(layout.reflexWeights, -L.inputWeight.bound, L.inputWeight.bound, L.inputWeight.scale);
  fill(layout.swingReflexWeights, -L.inputWeight.bound, L.inputWeight.bound, L.inputWeight.scale);
  return { lower, upper, scales };
}

// Engine-independent bits (detmath.ts): a link evolved under Node replays exactly in a browser.
// The kernels call their array forms, which allocate nothing (see `dm.expArray`).
const { sigmoidArray, tanhArray } = dm;

/**
 * A decoded network with its state. `step` allocates nothing; call `reset` between episodes.
 */
export class Network {
  readonly shape: NetworkShape;
  /** Current CPG neuron outputs σ(y + θ), for plots. */
  readonly neuronOutputs: Float64Array;
  /** Current outputs in [−1, 1]. */
  readonly outputs: Float64Array;
  /**
   * Per output, 1 while its leg's foot is on the ground: which reflex row it uses next step
   * (with `reflexGate`; otherwise unread). Set by the caller before `step`; starts at 1.
   */
  readonly stance: Uint8Array;
  private readonly w: Float64Array;
  private readonly theta: Float64Array;
  private readonly invTau: Float64Array;
  private readonly u: Float64Array;
  private readonly v: Float64Array;
  private readonly b: Float64Array;
  /** Reflex weights (outputs×inputs); empty without reflexes. */
  private readonly r: Float64Array;
  /** Swing reflex weights (outputs×inputs); empty without the gate. */
  private readonly sw: Float64Array;
  private readonly y: Float64Array;
  private readonly drive: Float64Array;
  /** y + θ, the sigmoids' arguments. */
  private readonly z: Float64Array;

  constructor(shape: NetworkShape, genome: ArrayLike<number>) {
    const layout = geneLayout(shape);
    if (genome.length !== layout.size) {
      const reflexes = layout.swingReflexWeights.length ? ', gated reflexes' : layout.reflexWeights.length ? ', reflexes' : '';
      throw new Error(`genome has ${genome.length} genes; a network with ${shape.inputs} inputs, ${shape.neurons} CPG neurons${reflexes} and ${shape.outputs} outputs needs ${layout.size}`);
    }
    this.shape = shape;
    // Plain loops: Float64Array.from with a mapping function cost a network 1 µs to build.
    const slice = (r: GeneRange) => {
      const out = new Float64Array(r.length);
      for (let i = 0; i < r.length; i++) out[i] = genome[r.offset + i];
      return out;
    };
    this.w = slice(layout.weights);
    this.theta = slice(layout.biases);
    this.invTau = slice(layout.logTau);
    for (let i = 0; i < this.invTau.length; i++) this.invTau[i] = 1 / dm.exp(this.invTau[i]);
    this.u = slice(layout.inputWeights);
    this.v = slice(layout.outputWeights);
    this.b = slice(layout.outputBiases);
    this.r = slice(layout.reflexWeights);
    this.sw = slice(layout.swingReflexWeights);
    this.y = new Float64Array(shape.neurons);
    this.drive = new Float64Array(shape.neurons);
    this.z = new Float64Array(shape.neurons);
    this.neuronOutputs = new Float64Array(shape.neurons);
    this.outputs = new Float64Array(shape.outputs);
    this.stance = new Uint8Array(shape.outputs);
    this.reset();
  }

  /**
   * Initial neuron states: small, distinct values (0.1, 0.2, …), the same for every genome, so
   * that no neuron starts in step with another. (A center-crossing CPG's equilibrium is at
   * y = −θ, every neuron at the middle of its sigmoid.) `mirrored`: that start's
   * image under a mirror (core/mirror.ts), so that a tied CPG told to turn right starts as the
   * mirror image of one told to turn left. 'swap' swaps the neurons in pairs (0 ↔ 1, 2 ↔ 3, an
   * odd last one kept); 'antiphase' turns the state over its centre, z → −z with z = y + θ.
   */
  reset(mirrored?: MirrorKind): void {
    const { y, theta } = this;
    const n = y.length;
    for (let i = 0; i < n; i++) y[i] = 0.1 * ((mirrored === 'swap' && !(i === n - 1 && n % 2 === 1) ? i ^ 1 : i) + 1);
    if (mirrored === 'antiphase') for (let i = 0; i < n; i++) y[i] = -y[i] - 2 * theta[i];
    this.refreshNeuronOutputs();
    this.outputs.fill(0);
    this.stance.fill(1);
  }

  /** Advances the CPG by `dt` seconds under `inputs` and recomputes the outputs. */
  step(inputs: ArrayLike<number>, dt: number): Float64Array {
    const { inputs: nIn, outputs: nOut, neurons: n } = this.shape;
    const { w, u, v, b, y, drive, neuronOutputs: s, outputs } = this;
    if (n === 0) {
      for (let m = 0; m < nOut; m++) {
        let a = b[m];
        for (let k = 0; k < nIn; k++) a += u[m * nIn + k] * inputs[k];
        outputs[m] = a;
      }
      tanhArray(outputs, outputs, nOut);
      return outputs;
    }
    if (n === 3) return this.step3(inputs, dt);
    for (let i = 0; i < n; i++) {
      let a = -y[i];
      for (let j = 0; j < n; j++) a += w[i * n + j] * s[j];
      for (let k = 0; k < nIn; k++) a += u[i * nIn + k] * inputs[k];
      drive[i] = a;
    }
    for (let i = 0; i < n; i++) y[i] += dt * this.invTau[i] * drive[i];
    this.refreshNeuronOutputs();
    const reflexes = this.r.length > 0;
    for (let m = 0; m < nOut; m++) {
      let a = b[m];
      for (let i = 0; i < n; i++) a += v[m * n + i] * s[i];
      outputs[m] = a;
      if (reflexes) this.addReflexes(m, inputs);
    }
    tanhArray(outputs, outputs, nOut);
    return outputs;
  }

  /**
   * `step` for three neurons (the default), unrolled: the same operations in the same order,
   * so the same bits, with the inputs read once for all three neurons; 1.3–1.5× faster.
   */
  private step3(inputs: ArrayLike<number>, dt: number): Float64Array {
    const { inputs: nIn, outputs: nOut } = this.shape;
    const { w, u, v, b, y, invTau, theta, z, neuronOutputs: s, outputs } = this;
    const s0 = s[0];
    const s1 = s[1];
    const s2 = s[2];
    let a0 = -y[0] + w[0] * s0 + w[1] * s1 + w[2] * s2;
    let a1 = -y[1] + w[3] * s0 + w[4] * s1 + w[5] * s2;
    let a2 = -y[2] + w[6] * s0 + w[7] * s1 + w[8] * s2;
    for (let k = 0; k < nIn; k++) {
      const x = inputs[k];
      a0 += u[k] * x;
      a1 += u[nIn + k] * x;
      a2 += u[2 * nIn + k] * x;
    }
    const y0 = y[0] + dt * invTau[0] * a0;
    const y1 = y[1] + dt * invTau[1] * a1;
    const y2 = y[2] + dt * invTau[2] * a2;
    y[0] = y0;
    y[1] = y1;
    y[2] = y2;
    z[0] = y0 + theta[0];
    z[1] = y1 + theta[1];
    z[2] = y2 + theta[2];
    sigmoidArray(z, s, 3);
    const t0 = s[0];
    const t1 = s[1];
    const t2 = s[2];
    // Tested once, not per output: the controller without reflexes pays nothing for them.
    const reflexes = this.r.length > 0;
    for (let m = 0; m < nOut; m++) {
      outputs[m] = b[m] + v[3 * m] * t0 + v[3 * m + 1] * t1 + v[3 * m + 2] * t2;
      if (reflexes) this.addReflexes(m, inputs);
    }
    tanhArray(outputs, outputs, nOut);
    return outputs;
  }

  /** Adds output m's reflexes (the network has them) to `outputs[m]`: its stance row, or its swing row while its leg is in the air. */
  private addReflexes(m: number, inputs: ArrayLike<number>): void {
    const nIn = this.shape.inputs;
    const r = this.sw.length > 0 && this.stance[m] === 0 ? this.sw : this.r;
    let a = this.outputs[m];
    for (let k = 0; k < nIn; k++) a += r[m * nIn + k] * inputs[k];
    this.outputs[m] = a;
  }

  private refreshNeuronOutputs(): void {
    const { y, theta, z } = this;
    for (let i = 0; i < y.length; i++) z[i] = y[i] + theta[i];
    sigmoidArray(z, this.neuronOutputs, y.length);
  }
}

/** Center-crossing biases (Mathayomchan & Beer 2002): θ_i = −½ Σ_j W_ij. */
export function centerCrossingBiases(weights: ArrayLike<number>, n: number): Float64Array {
  const theta = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    let sum = 0;
    for (let j = 0; j < n; j++) sum += weights[i * n + j];
    theta[i] = -sum / 2;
  }
  return theta;
}

export interface Oscillation {
  oscillates: boolean;
  /** Peak-to-peak of the first neuron's output σ(y + θ) after the transient, in [0, 1]. */
  amplitude: number;
  /** Mean period in seconds, NaN when fewer than two cycles were seen. */
  period: number;
  cycles: number;
}

/**
 * Runs the CPG alone (zero inputs) for `seconds` and measures the first neuron's rhythm over
 * the second half. A CPG counts as oscillating with an amplitude ≥ `minAmplitude` and at least
 * three cycles.
 */
export function measureOscillation(
  shape: NetworkShape,
  genome: ArrayLike<number>,
  { dt = 0.005, seconds = 20, minAmplitude = 0.1 } = {},
): Oscillation {
  if (shape.neurons === 0) return { oscillates: false, amplitude: 0, period: NaN, cycles: 0 };
  const steps = Math.round(seconds / dt);
  const trace = freeRunTrace(shape, genome, dt, steps, steps - Math.floor(steps / 2));
  let lo = Infinity;
  let hi = -Infinity;
  // An index loop: `for … of` allocated an iterator result per element (88 kB a test).
  for (let t = 0; t < trace.length; t++) {
    lo = Math.min(lo, trace[t]);
    hi = Math.max(hi, trace[t]);
  }
  const amplitude = hi - lo;
  const mid = (hi + lo) / 2;
  let first = -1;
  let last = -1;
  let count = 0;
  for (let t = 1; t < trace.length; t++) {
    if (trace[t - 1] < mid && trace[t] >= mid) {
      if (first < 0) first = t;
      last = t;
      count++;
    }
  }
  const cycles = Math.max(0, count - 1);
  const period = cycles > 0 ? ((last - first) / cycles) * dt : NaN;
  return { oscillates: amplitude >= minAmplitude && cycles >= 3, amplitude, period, cycles };
}

/**
 * The first neuron's output σ(y₀ + θ₀) over the last `keep` of `steps` Euler steps of the CPG
 * alone under zero inputs: the trajectory `Network.step` follows, bit for bit (a zero input
 * adds ±0, which changes no sum), without the input and output layers it would also compute.
 * The eligibility test runs it for every episode (2 free-run steps per physics step by
 * default), so it is kept to the CPG's own n² + n work, and the default size has its own kernel.
 */
export function freeRunTrace(shape: NetworkShape, genome: ArrayLike<number>, dt: number, steps: number, keep: number): Float64Array {
  const n = shape.neurons;
  const layout = geneLayout(shape);
  if (genome.length !== layout.size) throw new Error(`genome has ${genome.length} genes; this network needs ${layout.size}`);
  const w = new Float64Array(n * n);
  const theta = new Float64Array(n);
  /** dt / τ_i: Network.step's `dt * invTau[i] * drive` is (dt · invTau) · drive, the same product. */
  const rate = new Float64Array(n);
  for (let i = 0; i < n * n; i++) w[i] = genome[layout.weights.offset + i];
  for (let i = 0; i < n; i++) {
    theta[i] = genome[layout.biases.offset + i];
    rate[i] = dt * (1 / dm.exp(genome[layout.logTau.offset + i]));
  }
  const trace = new Float64Array(keep);
  if (n === 3) freeRun3(w, theta, rate, steps, trace);
  else freeRunN(n, w, theta, rate, steps, trace);
  return trace;
}

/** The general kernel: states in small arrays. */
function freeRunN(n: number, w: Float64Array, theta: Float64Array, rate: Float64Array, steps: number, trace: Float64Array): void {
  const y = new Float64Array(n);
  const s = new Float64Array(n);
  const next = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    y[i] = 0.1 * (i + 1); // as Network.reset
    s[i] = y[i] + theta[i];
  }
  sigmoidArray(s, s, n);
  const from = steps - trace.length;
  for (let t = 0; t < steps; t++) {
    for (let i = 0; i < n; i++) {
      let a = -y[i];
      for (let j = 0; j < n; j++) a += w[i * n + j] * s[j];
      next[i] = y[i] + rate[i] * a;
    }
    for (let i = 0; i < n; i++) {
      y[i] = next[i];
      s[i] = next[i] + theta[i];
    }
    sigmoidArray(s, s, n);
    if (t >= from) trace[t - from] = s[0];
  }
}

/**
 * Three neurons with the weights and the states y in locals (registers), the outputs σ in one
 * small array for `sigmoidArray`: 1.0–1.35× the general kernel's speed (93–125 against 125 ns
 * a step), the same operations in the same order.
 */
function freeRun3(w: Float64Array, theta: Float64Array, rate: Float64Array, steps: number, trace: Float64Array): void {
  const w00 = w[0], w01 = w[1], w02 = w[2], w10 = w[3], w11 = w[4], w12 = w[5], w20 = w[6], w21 = w[7], w22 = w[8];
  const th0 = theta[0], th1 = theta[1], th2 = theta[2];
  const k0 = rate[0], k1 = rate[1], k2 = rate[2];
  let y0 = 0.1;
  let y1 = 0.1 * 2;
  let y2 = 0.1 * 3;
  const s = new Float64Array([y0 + th0, y1 + th1, y2 + th2]);
  sigmoidArray(s, s, 3);
  const from = steps - trace.length;
  for (let t = 0; t < steps; t++) {
    const a0 = -y0 + w00 * s[0] + w01 * s[1] + w02 * s[2];
    const a1 = -y1 + w10 * s[0] + w11 * s[1] + w12 * s[2];
    const a2 = -y2 + w20 * s[0] + w21 * s[1] + w22 * s[2];
    y0 += k0 * a0;
    y1 += k1 * a1;
    y2 += k2 * a2;
    s[0] = y0 + th0;
    s[1] = y1 + th1;
    s[2] = y2 + th2;
    sigmoidArray(s, s, 3);
    if (t >= from) trace[t - from] = s[0];
  }
}
