/**
 * A left–right mirror-symmetric controller (settings.controller.mirror): the right leg's
 * weights are the left leg's, mirrored, as in evolved CPG walkers since Reil and Husbands (2002)
 * and the symmetry losses of learnt locomotion (Yu, Turk and Liu 2018). The network is the
 * usual one; only the genes are tied: each gene has a partner, its mirror image, and a sign.
 *
 * The mirror swaps the paired actuators, the paired inputs (a left joint's angle for the
 * right's, one foot's contact for the other's) and the CPG's neurons in pairs (0 ↔ 1, 2 ↔ 3; an
 * odd last neuron is its own image), and negates the inputs that point sideways (the head's
 * sideways velocity and the gravity direction's sideways part). A network whose genes equal
 * their partners' times the signs acts on a mirrored body as it does on the body: its gaits
 * can still be asymmetric (the legs may run half a cycle apart, or not), its weights cannot.
 */
import { geneLayout, Network, type NetworkShape } from './network.ts';

/** How the network's inputs and outputs map onto their mirror images. */
export interface IoMirror {
  /** The input each input mirrors onto (itself for a central one). */
  inputPartner: ArrayLike<number>;
  /** ±1: an input that points sideways changes sign in the mirror. */
  inputSign: ArrayLike<number>;
  /** The output each output mirrors onto. */
  outputPartner: ArrayLike<number>;
}

/** Each gene's mirror image and sign; a gene is free when it is its image's lower index (or its own image with sign +1). */
export interface GeneMirror {
  partner: Int32Array;
  sign: Float64Array;
}

/** The neuron each CPG neuron mirrors onto: pairs (0, 1), (2, 3), …; an odd last one is its own. */
export function neuronPartner(n: number): Int32Array {
  return Int32Array.from({ length: n }, (_, i) => (i === n - 1 && n % 2 === 1 ? i : i ^ 1));
}

/** The mirror of every gene of a network of `shape` (its layout is network.ts's). */
export function geneMirror(shape: NetworkShape, io: IoMirror): GeneMirror {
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
  tie(layout.weights.offset, n, n, m, m);
  tie(layout.biases.offset, n, 1, m, one);
  tie(layout.logTau.offset, n, 1, m, one);
  if (n > 0) tie(layout.inputWeights.offset, n, inputs, m, mi, io.inputSign);
  else tie(layout.inputWeights.offset, outputs, inputs, mo, mi, io.inputSign);
  tie(layout.outputWeights.offset, outputs, n, mo, m);
  tie(layout.outputBiases.offset, outputs, 1, mo, one);
  if (layout.reflexWeights.length) tie(layout.reflexWeights.offset, outputs, inputs, mo, mi, io.inputSign);
  if (layout.swingReflexWeights.length) tie(layout.swingReflexWeights.offset, outputs, inputs, mo, mi, io.inputSign);
  for (let g = 0; g < layout.size; g++) {
    if (partner[partner[g]] !== g || sign[partner[g]] !== sign[g]) throw new Error(`the mirror is not an involution at gene ${g}`);
  }
  return { partner, sign };
}

/** Whether gene `g` is free (evolved) rather than tied to a free one (or to zero). */
export function isFree(mirror: GeneMirror, g: number): boolean {
  const p = mirror.partner[g];
  return p > g || (p === g && mirror.sign[g] > 0);
}

/**
 * Ties `genome` in place: each gene that is not free becomes its free partner times the sign
 * (exact in float32: the sign is ±1), and a gene that is its own image with sign −1 becomes 0.
 */
export function mirrorGenome(mirror: GeneMirror, genome: Float32Array): Float32Array {
  for (let g = 0; g < genome.length; g++) {
    const p = mirror.partner[g];
    if (p > g) genome[p] = mirror.sign[g] * genome[g];
    else if (p === g && mirror.sign[g] < 0) genome[g] = 0;
  }
  return genome;
}

/**
 * Whether a tied CPG's mirrored neurons 0 and 1 run against each other on their own (zero
 * inputs; Pearson's r of their outputs below 0 over the second half of `seconds`): the legs then
 * alternate. A mirrored CPG may as well settle with the pair in step, and then both legs move
 * alike and the biped cannot walk.
 */
export function alternates(shape: NetworkShape, genome: ArrayLike<number>, { dt = 0.005, seconds = 10 } = {}): boolean {
  if (shape.neurons < 2) return true;
  const network = new Network(shape, genome);
  const zero = new Float64Array(shape.inputs);
  const steps = Math.round(seconds / dt);
  let n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (let t = 0; t < steps; t++) {
    network.step(zero, dt);
    if (t < steps / 2) continue;
    const [a, b] = network.neuronOutputs;
    n++;
    sa += a;
    sb += b;
    saa += a * a;
    sbb += b * b;
    sab += a * b;
  }
  const cov = sab / n - (sa / n) * (sb / n);
  const spread = Math.sqrt((saa / n - (sa / n) ** 2) * (sbb / n - (sb / n) ** 2));
  return spread > 0 && cov / spread < 0;
}
