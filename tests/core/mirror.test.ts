import { describe, expect, it } from 'vitest';
import { getCharacter } from '../../src/characters/registry.ts';
import { alternates, geneMirror, isFree, mirrorGenome, neuronPartner, type GeneMirror, type IoMirror } from '../../src/core/mirror.ts';
import { geneLayout, Network, type CpgSize, type NetworkShape } from '../../src/core/network.ts';
import { centerCrossingGenome } from '../../src/core/init.ts';
import { createRng } from '../../src/core/random.ts';
import { esConfigFor, initialPopulation, mirrorFor } from '../../src/evaluate/evolution.ts';
import { characterShape, inputNames, ioMirror } from '../../src/sim/sensors.ts';
import { evolvedAlike } from '../fixtures/evolved-alike.ts';
import { testSettings } from '../fixtures/settings.ts';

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

  it('is refused, with the reason, for a character without a left and a right, and for a CPG of 2 or 3', () => {
    expect(() => ioMirror(getCharacter('monoped'))).toThrow('a mirrored controller is defined for the biped only; the monoped has no left–right pairs of actuators');
    expect(() => ioMirror(getCharacter('quadruped'))).toThrow('the quadruped has no left–right pairs');
    const s = testSettings('biped');
    s.controller.mirror = true;
    expect(() => mirrorFor(s, biped, characterShape(biped, 2))).toThrow('two mirrored neurons cannot oscillate');
    expect(() => mirrorFor(s, biped, characterShape(biped, 3))).toThrow('three mirrored neurons oscillate with both legs in step');
  });

  it.each(SHAPES)('ties every gene to its image (%i neurons, reflexes %s, gate %s): idempotent, half of them free', (neurons, reflexes, gate) => {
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

  it.each([0, 3] as const)('acts on the mirrored body as on the body (%i neurons; the CPG silent)', (neurons) => {
    const shape: NetworkShape = characterShape(biped, neurons, true, true);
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

  it('evolves tied genomes only, from a tied initial population whose legs alternate, alike with workers', async () => {
    const s = testSettings('biped', { seed: 4, population: 6, generations: 2, seconds: 0.5 });
    s.controller.mirror = true;
    s.controller.neurons = 4;
    const shape = characterShape(biped, s.controller.neurons, s.controller.reflexes, s.controller.reflexGate);
    const mirror = mirrorFor(s, biped, shape)!;
    const config = esConfigFor(s, biped, shape);
    for (let i = 0; i < config.numDims; i++) expect(config.geneScales![i] > 0).toBe(isFree(mirror, i));
    const tied = (g: ArrayLike<number>) => Array.from(g).every((x, i) => g[mirror.partner[i]] === mirror.sign[i] * x);
    const initial = initialPopulation(s, shape, config, 0, mirror);
    expect(initial.every(tied)).toBe(true);
    expect(initial.every((g) => alternates(shape, g))).toBe(true);
    // Drawn without that test, some tied CPGs oscillate with the pair in step.
    const rng = createRng(1);
    const drawn = Array.from({ length: 20 }, () => centerCrossingGenome(shape, rng, { targetPeriod: 0.8, tie: (g) => void mirrorGenome(mirror, g) }));
    expect(drawn.filter((g) => alternates(shape, g)).length).toBeLessThan(20);
    const run = await evolvedAlike(s);
    expect(run.state.population.every(tied)).toBe(true);
    expect(tied(run.best.genome)).toBe(true);
    s.controller.mirror = false;
    expect(mirrorFor(s, biped, shape)).toBeUndefined();
  }, 120_000);
});
