/**
 * A left–right mirror-symmetric controller (settings.controller.mirror): the right leg's
 * weights are the left leg's, mirrored, as in evolved CPG walkers since Reil and Husbands (2002)
 * and the symmetry losses of learnt locomotion (Yu, Turk and Liu 2018). The network is the
 * usual one; only the genes are tied: each gene has a partner, its mirror image, and a sign.
 *
 * The mirror swaps the paired actuators and the paired inputs (a left joint's angle for the
 * right's, one foot's contact for the other's), and negates the inputs that point sideways (the
 * head's sideways velocity and the gravity direction's sideways part). What it does to the CPG
 * is the kind:
 * - 'swap' pairs its neurons (0 ↔ 1, 2 ↔ 3; an odd last neuron is its own image). It needs 4:
 *   a tied pair cannot oscillate against itself, and with three the pair runs in step
 *   (evolution.ts's `mirrorFor`). The legs may run half a cycle apart, or not.
 * - 'antiphase' keeps every neuron and turns the CPG's state over its centre, z → −z with
 *   z = y + θ, for any size. A CTRNN whose biases cross the centre exactly (θ = −½ W·1,
 *   Mathayomchan and Beer 2002) is odd in z, so this is a symmetry of the CPG itself, and a
 *   symmetric limit cycle has z(t + T/2) = −z(t): the mirror image is the same CPG half a cycle
 *   later. So each right motor reads the CPG with its left image's weights negated (σ(−z) =
 *   1 − σ(z)), the CPG reads each right sensor with the left's weight negated, and the biases
 *   are derived: θ from W, a right motor's from its left image's (`mirrorGenome`). The legs
 *   then run half a cycle apart by construction, with the default 3 neurons.
 *
 * A network so tied acts on a mirrored body as it does on the body (the CPG's state mirrored
 * too); its gaits can still limp, its weights cannot.
 */
import { centerCrossingBiases, GENE_LIMITS, geneLayout, Network, type GeneLayout, type NetworkShape } from './network.ts';

export type MirrorKind = 'swap' | 'antiphase';
export const MIRROR_KINDS: readonly MirrorKind[] = ['swap', 'antiphase'];

/** How the network's inputs and outputs map onto their mirror images. */
export interface IoMirror {
  /** The input each input mirrors onto (itself for a central one). */
  inputPartner: ArrayLike<number>;
  /** ±1: an input that points sideways changes sign in the mirror. */
  inputSign: ArrayLike<number>;
  /** The output each output mirrors onto. */
  outputPartner: ArrayLike<number>;
}

/**
 * Each gene's mirror image and sign; a gene is free when it is its image's lower index (or its
 * own image with sign +1). With 'antiphase' (and a CPG), the CPG's biases and the right motors'
 * biases are derived rather than copied (`mirrorGenome`).
 */
export interface GeneMirror {
  kind: MirrorKind;
  shape: NetworkShape;
  /** The output each output mirrors onto. */
  outputPartner: Int32Array;
  partner: Int32Array;
  sign: Float64Array;
}

/** The neuron each CPG neuron mirrors onto: pairs (0, 1), (2, 3), …; an odd last one is its own. */
export function neuronPartner(n: number): Int32Array {
  return Int32Array.from({ length: n }, (_, i) => (i === n - 1 && n % 2 === 1 ? i : i ^ 1));
}

/**
 * Why the swap mirror cannot tie a CPG of `neurons`, or undefined where it can (0 or 4; evolution.ts's
 * `mirrorFor` refuses the rest). Swapped, W01 = W10: a symmetric pair of CTRNN neurons settles, it cannot
 * oscillate (Cohen–Grossberg). Three, a pair and a neuron of its own, oscillate with the pair in step: none
 * of 40 tied initial CPGs alternated (session 29), so the legs would move alike. Four: 13 of 40.
 */
export function swapRefusal(neurons: number): string | undefined {
  if (neurons === 2) return 'two mirrored neurons cannot oscillate';
  if (neurons === 3) return 'three mirrored neurons oscillate with both legs in step';
  return undefined;
}

/** The mirror of every gene of a network of `shape` (its layout is network.ts's). */
export function geneMirror(shape: NetworkShape, io: IoMirror, kind: MirrorKind = 'swap'): GeneMirror {
  const { inputs, outputs, neurons: n } = shape;
  const layout = geneLayout(shape);
  if (io.inputPartner.length !== inputs || io.inputSign.length !== inputs || io.outputPartner.length !== outputs) {
    throw new Error(`the mirror maps ${io.inputPartner.length} inputs and ${io.outputPartner.length} outputs; the network has ${inputs} and ${outputs}`);
  }
  const partner = Int32Array.from({ length: layout.size }, (_, g) => g);
  const sign = new Float64Array(layout.size).fill(1);
  const m = neuronPartner(n);
  const mo = io.outputPartner;
  const mi = io.inputPartner;
  const tie = (offset: number, rows: number, cols: number, rowMap: ArrayLike<number>, colMap: ArrayLike<number>, colSign?: ArrayLike<number>): void => {
    for (let r = 0; r < rows; r++) {
      for (let c = 0; c < cols; c++) {
        const g = offset + r * cols + c;
        partner[g] = offset + rowMap[r] * cols + colMap[c];
        sign[g] = colSign ? colSign[c] : 1;
      }
    }
  };
  const one = [0];
  if (kind === 'antiphase' && n > 0) {
    const same = Int32Array.from({ length: Math.max(n, inputs, outputs) }, (_, i) => i);
    // The biases are their own images with sign −1, so not free: mirrorGenome derives them.
    tie(layout.biases.offset, n, 1, same, one, [-1]);
    tie(layout.inputWeights.offset, n, inputs, same, mi, Array.from(io.inputSign, (s) => -s));
    tie(layout.outputWeights.offset, outputs, n, mo, same, new Array<number>(n).fill(-1));
  } else {
    tie(layout.weights.offset, n, n, m, m);
    tie(layout.biases.offset, n, 1, m, one);
    tie(layout.logTau.offset, n, 1, m, one);
    if (n > 0) tie(layout.inputWeights.offset, n, inputs, m, mi, io.inputSign);
    else tie(layout.inputWeights.offset, outputs, inputs, mo, mi, io.inputSign);
    tie(layout.outputWeights.offset, outputs, n, mo, m);
  }
  tie(layout.outputBiases.offset, outputs, 1, mo, one);
  if (layout.reflexWeights.length) tie(layout.reflexWeights.offset, outputs, inputs, mo, mi, io.inputSign);
  if (layout.swingReflexWeights.length) tie(layout.swingReflexWeights.offset, outputs, inputs, mo, mi, io.inputSign);
  for (let g = 0; g < layout.size; g++) {
    if (partner[partner[g]] !== g || sign[partner[g]] !== sign[g]) throw new Error(`the mirror is not an involution at gene ${g}`);
  }
  return { kind, shape, outputPartner: Int32Array.from(mo), partner, sign };
}

/** Whether gene `g` is free (evolved) rather than tied to a free one (or to zero). */
export function isFree(mirror: GeneMirror, g: number): boolean {
  const p = mirror.partner[g];
  return p > g || (p === g && mirror.sign[g] > 0);
}

/**
 * Ties `genome` in place: each gene that is not free becomes its free partner times the sign
 * (exact in float32: the sign is ±1), and a gene that is its own image with sign −1 becomes 0.
 * With 'antiphase', then the derived biases (`centerAntiphase`).
 */
export function mirrorGenome(mirror: GeneMirror, genome: Float32Array): Float32Array {
  const layout = mirror.kind === 'antiphase' && mirror.shape.neurons > 0 ? geneLayout(mirror.shape) : undefined;
  if (layout) limitOutputSums(mirror, layout, genome);
  for (let g = 0; g < genome.length; g++) {
    const p = mirror.partner[g];
    if (p > g) genome[p] = mirror.sign[g] * genome[g];
    else if (p === g && mirror.sign[g] < 0) genome[g] = 0;
  }
  if (layout) centerAntiphase(mirror, layout, genome);
  return genome;
}

/** Σ_i V_mi: output m's weights from the CPG. */
function outputWeightSum(layout: GeneLayout, n: number, genome: Float32Array, m: number): number {
  const row = layout.outputWeights.offset + m * n;
  let sum = 0;
  for (let i = 0; i < n; i++) sum += genome[row + i];
  return sum;
}

/**
 * A motor's drive is V·σ(z) + b. Its image's, in the mirrored state, is −V·σ(−z) + b' =
 * V·σ(z) − Σ_i V_i + b', the same when b' = b + Σ_i V_i. Both biases stay within their bounds
 * (±4) only while |Σ_i V_i| ≤ 8, so a free motor row whose sum is beyond it is first moved back
 * to it, evenly over the weights that can still move (a projection onto the tied genomes within
 * bounds; it changes nothing once there, so tying twice is tying once).
 */
function limitOutputSums(mirror: GeneMirror, layout: GeneLayout, genome: Float32Array): void {
  const { neurons: n } = mirror.shape;
  const limit = 2 * GENE_LIMITS.outputBias.bound - 1e-4; // the margin keeps float32 rounding inside
  const bound = GENE_LIMITS.outputWeight.bound;
  mirror.outputPartner.forEach((image, m) => {
    if (image < m) return;
    const row = layout.outputWeights.offset + m * n;
    for (let pass = 0; pass < n; pass++) {
      const sum = outputWeightSum(layout, n, genome, m);
      if (Math.abs(sum) <= limit) return;
      const dir = Math.sign(sum);
      let movable = 0;
      for (let i = 0; i < n; i++) if (dir * genome[row + i] > -bound) movable++;
      const shift = (sum - dir * limit) / movable;
      for (let i = 0; i < n; i++) if (dir * genome[row + i] > -bound) genome[row + i] = Math.min(bound, Math.max(-bound, genome[row + i] - shift));
    }
  });
}

/** The derived genes of an antiphase mirror: θ = −½ W·1 (exactly center-crossing), and each right motor's bias from its left image's. */
function centerAntiphase(mirror: GeneMirror, layout: GeneLayout, genome: Float32Array): void {
  const { neurons: n } = mirror.shape;
  genome.set(centerCrossingBiases(genome.subarray(layout.weights.offset, layout.weights.offset + n * n), n), layout.biases.offset);
  const hi = GENE_LIMITS.outputBias.bound;
  mirror.outputPartner.forEach((image, m) => {
    if (image < m) return;
    const sum = outputWeightSum(layout, n, genome, m);
    const b = layout.outputBiases.offset;
    // Within [−4, 4] and [−4 − Σ, 4 − Σ], so that its image's bias is within its bounds too.
    genome[b + m] = Math.min(hi, hi - sum, Math.max(-hi, -hi - sum, genome[b + m]));
    genome[b + image] = genome[b + m] + sum;
  });
}

/**
 * Whether a tied CPG drives the legs half a cycle apart on its own (zero inputs, over the second
 * half of `seconds`). A swap mirror: its neurons 0 and 1 run against each other (Pearson's r of
 * their outputs below 0); a tied CPG may as well settle with the pair in step, and then both legs
 * move alike and the biped cannot walk. An antiphase mirror: its cycle is symmetric, each
 * neuron's mean output ½ (within 0.05; a cycle off the centre, or a neuron that saturates, is
 * not, and its image is another cycle).
 */
export function alternates(mirror: GeneMirror, genome: ArrayLike<number>, { dt = 0.005, seconds = 10 } = {}): boolean {
  const { shape } = mirror;
  if (shape.neurons < (mirror.kind === 'swap' ? 2 : 1)) return true;
  const network = new Network(shape, genome);
  const zero = new Float64Array(shape.inputs);
  const steps = Math.round(seconds / dt);
  // Over the second half: each neuron's summed output, and neurons 0 and 1's squares and product.
  const sum = new Float64Array(shape.neurons);
  let n = 0, saa = 0, sbb = 0, sab = 0;
  for (let t = 0; t < steps; t++) {
    network.step(zero, dt);
    if (t < steps / 2) continue;
    const out = network.neuronOutputs;
    n++;
    for (let i = 0; i < sum.length; i++) sum[i] += out[i];
    const [a, b] = out;
    saa += a * a;
    sbb += b * b;
    sab += a * b;
  }
  if (mirror.kind === 'antiphase') return sum.every((s) => Math.abs(s / n - 0.5) < 0.05);
  const [sa, sb] = sum;
  const cov = sab / n - (sa / n) * (sb / n);
  const spread = Math.sqrt((saa / n - (sa / n) ** 2) * (sbb / n - (sb / n) ** 2));
  return spread > 0 && cov / spread < 0;
}
