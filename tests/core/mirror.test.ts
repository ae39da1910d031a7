import { describe, expect, it } from 'vitest';
import { getCharacter } from '../../src/characters/registry.ts';
import { alternates, geneMirror, isFree, mirrorGenome, neuronPartner, type GeneMirror, type IoMirror, type MirrorKind } from '../../src/core/mirror.ts';
import { geneBounds, geneLayout, Network, type CpgSize, type NetworkShape } from '../../src/core/network.ts';
import { validateSettings } from '../../src/core/settings.ts';
import { centerCrossingGenome } from '../../src/core/init.ts';
import { createRng } from '../../src/core/random.ts';
import { esConfigFor, initialPopulation, mirrorFor } from '../../src/evaluate/evolution.ts';
import { characterShape, controllerShape, inputNames, ioMirror } from '../../src/sim/sensors.ts';
import { evolvedAlike } from '../fixtures/evolved-alike.ts';
import { bareSettings, testSettings, withPreset } from '../fixtures/settings.ts';

const biped = getCharacter('biped');
const io = ioMirror(biped);

/** A random genome, tied. */
function tiedGenome(mirror: GeneMirror, size: number, seed: number): Float32Array {
  const rng = createRng(seed);
  return mirrorGenome(mirror, Float32Array.from({ length: size }, () => rng.uniform(-3, 3)));
}

/** The mirror image of inputs (an input takes its image's value, with the image's sign). */
function mirroredInputs(m: IoMirror, inputs: ArrayLike<number>): Float64Array {
  return Float64Array.from({ length: inputs.length }, (_, k) => m.inputSign[k] * inputs[m.inputPartner[k]]);
}

const SHAPES: Array<[CpgSize, boolean, boolean]> = [
  [0, false, false],
  [2, false, false],
  [3, false, false],
  [3, true, false],
  [3, true, true],
  [4, true, true],
];

describe('a mirror-symmetric controller', () => {
  it("maps the biped's left inputs and actuators onto the right's, the sideways inputs negated", () => {
    const names = inputNames(biped);
    const image = names.map((n, k) => `${io.inputSign[k] < 0 ? '-' : ''}${names[io.inputPartner[k]]}`);
    expect(image.slice(0, 8)).toEqual(['angle hip_r', 'angle knee_r', 'angle ankle_r', 'angle hip_l', 'angle knee_l', 'angle ankle_l', 'contact foot_r', 'contact foot_l']);
    expect(image.slice(8)).toEqual(['head vx', '-head vy', 'head vz', 'gravity x', '-gravity y', 'gravity z']);
    expect(Array.from(io.outputPartner, (k) => biped.actuators[k])).toEqual(['hip_r', 'knee_r', 'ankle_r', 'hip_l', 'knee_l', 'ankle_l']);
    expect(Array.from(neuronPartner(3))).toEqual([1, 0, 2]);
    expect(Array.from(neuronPartner(4))).toEqual([1, 0, 3, 2]);
  });

  it("maps the quadruped's left legs onto its right legs, the spine onto itself", () => {
    const quadruped = getCharacter('quadruped');
    const q = ioMirror(quadruped);
    const names = inputNames(quadruped);
    const image = names.map((n, k) => `${q.inputSign[k] < 0 ? '-' : ''}${names[q.inputPartner[k]]}`);
    const legs = (order: string[]) => order.flatMap((leg) => ['hip_pitch', 'hip_roll', 'knee'].map((j) => `${leg}_${j}`));
    expect(image.slice(0, 13)).toEqual([...legs(['fr', 'fl', 'rr', 'rl']), 'spine'].map((j) => `angle ${j}`));
    expect(image.slice(13, 17)).toEqual(['fr', 'fl', 'rr', 'rl'].map((leg) => `contact ${leg}_foot`));
    expect(image.slice(17)).toEqual(['head vx', '-head vy', 'head vz', 'gravity x', '-gravity y', 'gravity z']);
    expect(Array.from(q.outputPartner, (k) => quadruped.actuators[k])).toEqual([...legs(['fr', 'fl', 'rr', 'rl']), 'spine']);
    // Antiphase: the spine, its own image, cannot follow the CPG (its image is the CPG half a cycle on); it keeps its bias and reflexes.
    const shape = characterShape(quadruped, 3, true);
    const mirror = geneMirror(shape, q, 'antiphase');
    const { outputWeights: V, outputBiases: B } = geneLayout(shape);
    const spine = quadruped.actuators.indexOf('spine');
    const g = tiedGenome(mirror, geneLayout(shape).size, 3);
    expect(Array.from(g.subarray(V.offset + 3 * spine, V.offset + 3 * spine + 3))).toEqual([0, 0, 0]);
    expect(isFree(mirror, B.offset + spine)).toBe(true);
  });

  it('is refused, with the reason, for a character without a left and a right, and the swap for a CPG of 2 or 3', () => {
    expect(() => ioMirror(getCharacter('monoped'))).toThrow('a mirrored controller needs a left and a right (the biped, the quadruped); the monoped has no left–right pairs of actuators');
    const spineless = { ...getCharacter('quadruped'), mirrorMidline: [] };
    expect(() => ioMirror(spineless)).toThrow("quadruped: actuator 'spine' has no mirror image");
    expect(() => ioMirror({ ...spineless, mirrorMidline: ['spine', 'fl_knee'] })).toThrow("quadruped: actuator 'fl_knee' is in a left–right pair and on the midline");
    expect(() => ioMirror({ ...spineless, mirrorMidline: ['spine', 'tail'] })).toThrow("quadruped: the midline names no actuator 'tail'");
    const s = testSettings('biped');
    s.controller.mirror = 'swap';
    expect(() => mirrorFor(s, biped, characterShape(biped, 2))).toThrow('two mirrored neurons cannot oscillate');
    expect(() => mirrorFor(s, biped, characterShape(biped, 3))).toThrow('the swap mirror needs 0 or 4 CPG neurons (three mirrored neurons oscillate with both legs in step); the antiphase mirror takes any');
    s.controller.mirror = 'antiphase';
    for (const n of [0, 2, 3, 4] as const) expect(mirrorFor(s, biped, characterShape(biped, n))?.kind).toBe('antiphase');
  });

  it('reads the flag of version 8 as the swap, and refuses a kind it does not know', () => {
    const s = testSettings('biped');
    const saved = (mirror: unknown) => validateSettings({ ...s, controller: { ...s.controller, mirror } });
    expect(saved(true)).toMatchObject({ ok: true, value: { controller: { mirror: 'swap' } } });
    expect(saved(false)).toMatchObject({ ok: true, value: { controller: { mirror: 'none' } } });
    expect(saved('sideways')).toEqual({ ok: false, error: 'mirror must be one of none, swap, antiphase; got "sideways"' });
  });

  it.each(SHAPES)('swap: ties every gene to its image (%i neurons, reflexes %s, gate %s): idempotent, half of them free', (neurons, reflexes, gate) => {
    const shape = characterShape(biped, neurons, reflexes, gate);
    const mirror = geneMirror(shape, io);
    const size = geneLayout(shape).size;
    const g = tiedGenome(mirror, size, 7);
    for (let i = 0; i < size; i++) expect(g[mirror.partner[i]] === mirror.sign[i] * g[i]).toBe(true); // ±0 alike
    expect(mirrorGenome(mirror, Float32Array.from(g))).toEqual(g);
    const free = Array.from({ length: size }, (_, i) => isFree(mirror, i)).filter(Boolean).length;
    const selfImages = Array.from(mirror.partner).filter((p, i) => p === i).length;
    // Pairs give one free gene each; a gene that is its own image is free unless it must be 0.
    expect(free).toBeGreaterThanOrEqual((size - selfImages) / 2);
    expect(free).toBeLessThanOrEqual((size + selfImages) / 2);
  });

  it.each(SHAPES)('antiphase: ties idempotently within the genes\' bounds, its biases derived (%i neurons, reflexes %s, gate %s)', (neurons, reflexes, gate) => {
    const shape = characterShape(biped, neurons, reflexes, gate);
    const mirror = geneMirror(shape, io, 'antiphase');
    const layout = geneLayout(shape);
    const { lower, upper } = geneBounds(shape);
    for (const seed of [7, 8, 9]) {
      // Free genes anywhere within their bounds: the output weights' sums then often lie beyond what two biases of ±4 can carry.
      const rng = createRng(seed);
      const g = mirrorGenome(mirror, Float32Array.from(lower, (lo, i) => rng.uniform(lo, upper[i])));
      expect(mirrorGenome(mirror, Float32Array.from(g))).toEqual(g);
      expect(Array.from(g).every((x, i) => x >= lower[i] && x <= upper[i])).toBe(true);
      for (let i = 0; i < neurons; i++) {
        let sum = 0;
        for (let j = 0; j < neurons; j++) sum += g[layout.weights.offset + i * neurons + j];
        expect(g[layout.biases.offset + i]).toBeCloseTo(-sum / 2, 5);
        expect(isFree(mirror, layout.biases.offset + i)).toBe(false);
      }
    }
  });

  it('antiphase: the CPG drive and the motors, at the mirrored state (z → −z) and inputs, are the mirrored ones (3 neurons, gated reflexes)', () => {
    const shape: NetworkShape = characterShape(biped, 3, true, true);
    const mirror = geneMirror(shape, io, 'antiphase');
    const { weights: W, biases: T, inputWeights: U, outputWeights: V, outputBiases: B, reflexWeights: R } = geneLayout(shape);
    const { inputs: nIn, outputs: nOut } = shape;
    const n = 3;
    const rng = createRng(5);
    const g = tiedGenome(mirror, geneLayout(shape).size, 13);
    const sigma = (x: number) => 1 / (1 + Math.exp(-x));
    // The CPG of network.ts in z = y + θ: τ dz/dt = −z + θ + W σ(z) + U x; a stance motor's drive V σ(z) + R x + b.
    const dz = (z: number[], x: ArrayLike<number>) =>
      z.map((zi, i) => -zi + g[T.offset + i] + z.reduce((a, zj, j) => a + g[W.offset + i * n + j] * sigma(zj), 0) + Array.from(x).reduce((a, xk, k) => a + g[U.offset + i * nIn + k] * xk, 0));
    const drive = (z: number[], x: ArrayLike<number>) =>
      Array.from({ length: nOut }, (_, m) => g[B.offset + m] + z.reduce((a, zi, i) => a + g[V.offset + m * n + i] * sigma(zi), 0) + Array.from(x).reduce((a, xk, k) => a + g[R.offset + m * nIn + k] * xk, 0));
    for (let t = 0; t < 20; t++) {
      const z = Array.from({ length: n }, () => rng.uniform(-6, 6));
      const x = Float64Array.from({ length: nIn }, () => rng.uniform(-1, 1));
      const [a, b] = [dz(z, x), dz(z.map((v) => -v), mirroredInputs(io, x))];
      for (let i = 0; i < n; i++) expect(b[i]).toBeCloseTo(-a[i], 5); // float32 genes: θ and the biases are rounded
      const [p, q] = [drive(z, x), drive(z.map((v) => -v), mirroredInputs(io, x))];
      for (let m = 0; m < nOut; m++) expect(q[io.outputPartner[m]]).toBeCloseTo(p[m], 5);
    }
  });

  it('antiphase: a tied CPG on its own drives each right motor as its left image half a cycle later', () => {
    const shape = characterShape(biped, 3, true);
    const mirror = geneMirror(shape, io, 'antiphase');
    const rng = createRng(2);
    const genomes = Array.from({ length: 5 }, () => centerCrossingGenome(shape, rng, { targetPeriod: 0.8, tie: (g) => void mirrorGenome(mirror, g), accept: (g) => alternates(mirror, g) }));
    const dt = 0.005;
    const half = Math.round(0.4 / dt);
    for (const g of genomes) {
      const network = new Network(shape, g);
      const zero = new Float64Array(shape.inputs);
      const left: number[] = [];
      const right: number[] = [];
      for (let t = 0; t < 2000; t++) {
        const out = network.step(zero, dt);
        left.push(out[0]); // hip_l
        right.push(out[io.outputPartner[0]]);
      }
      // The least misfit over lags near half the initial period (its τ scaled it to 0.8 s): the right repeats the left.
      let best = Infinity;
      for (let lag = half - 20; lag <= half + 20; lag++) {
        let misfit = 0;
        for (let t = 1000; t < 1800; t++) misfit = Math.max(misfit, Math.abs(right[t + lag] - left[t]));
        best = Math.min(best, misfit);
      }
      expect(best).toBeLessThan(0.02);
    }
  });

  it("negates the turn input: a left turn's mirror image is a right turn", () => {
    const turning = ioMirror(biped, true);
    const names = inputNames(biped, true);
    expect(names.at(-1)).toBe('turn');
    const last = names.length - 1;
    expect([turning.inputPartner[last], turning.inputSign[last]]).toEqual([last, -1]);
    expect(Array.from(turning.inputPartner).slice(0, -1)).toEqual(Array.from(io.inputPartner));
  });

  it.each([[0, false], [3, false], [3, true]] as const)('acts on the mirrored body as on the body (%i neurons; the CPG silent; a turn input %s, negated)', (neurons, turn) => {
    const shape: NetworkShape = characterShape(biped, neurons, true, true, turn);
    const io = ioMirror(biped, turn);
    const mirror = geneMirror(shape, io);
    const layout = geneLayout(shape);
    const g = tiedGenome(mirror, layout.size, 11);
    // Without the CPG's output weights the outputs are the reflexes' alone, a function of the inputs.
    g.fill(0, layout.outputWeights.offset, layout.outputWeights.offset + layout.outputWeights.length);
    const [a, b] = [new Network(shape, g), new Network(shape, g)];
    const rng = createRng(3);
    for (let t = 0; t < 20; t++) {
      const inputs = Float64Array.from({ length: shape.inputs }, () => rng.uniform(-1, 1));
      a.stance.set([1, 1, 1, 0, 0, 0]);
      b.stance.set([0, 0, 0, 1, 1, 1]); // the other leg is on the ground in the mirror image
      const out = Float64Array.from(a.step(inputs, 0.01));
      const image = b.step(mirroredInputs(io, inputs), 0.01);
      for (let m = 0; m < shape.outputs; m++) expect(image[io.outputPartner[m]]).toBeCloseTo(out[m], 12);
    }
  });

  it.each([['swap', 4], ['antiphase', 3]] as Array<[MirrorKind, CpgSize]>)('%s (%i neurons): evolves tied genomes only, from a tied initial population whose legs alternate, alike with workers', async (kind, neurons) => {
    const s = testSettings('biped', { seed: 4, population: 6, generations: 2, seconds: 0.5 });
    s.controller.mirror = kind;
    s.controller.neurons = neurons;
    const shape = characterShape(biped, s.controller.neurons, s.controller.reflexes, s.controller.reflexGate);
    const mirror = mirrorFor(s, biped, shape)!;
    const config = esConfigFor(s, biped, shape);
    for (let i = 0; i < config.numDims; i++) expect(config.geneScales![i] > 0).toBe(isFree(mirror, i));
    const tied = (g: ArrayLike<number>) => mirrorGenome(mirror, Float32Array.from(g)).every((x, i) => Object.is(x, g[i]));
    const initial = initialPopulation(s, shape, config, 0, mirror);
    expect(initial.every(tied)).toBe(true);
    expect(initial.every((g) => alternates(mirror, g))).toBe(true);
    // Drawn without that test, some tied CPGs oscillate with the pair in step, or off the centre.
    const rng = createRng(1);
    const drawn = Array.from({ length: 20 }, () => centerCrossingGenome(shape, rng, { targetPeriod: 0.8, tie: (g) => void mirrorGenome(mirror, g) }));
    expect(drawn.filter((g) => alternates(mirror, g)).length).toBeLessThan(20);
    const run = await evolvedAlike(s);
    expect(run.state.population.every(tied)).toBe(true);
    expect(tied(run.best.genome)).toBe(true);
    s.controller.mirror = 'none';
    expect(mirrorFor(s, biped, shape)).toBeUndefined();
  }, 120_000);

  it("builds the initial population of the biped turn preset's third start (seed 1's ran out of attempts at 200)", () => {
    const s = withPreset(bareSettings('biped', 'left', 1));
    const shape = controllerShape(biped, s.controller);
    const mirror = mirrorFor(s, biped, shape)!;
    const initial = initialPopulation(s, shape, esConfigFor(s, biped, shape, mirror), 2, mirror);
    expect(initial.length).toBe(100);
    expect(initial.every((g) => alternates(mirror, g))).toBe(true);
  }, 60_000);
});
