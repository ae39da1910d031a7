import { afterEach, describe, expect, it } from 'vitest';
import { createCharacterSim, readModelXml } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { centerCrossingGenome } from '../../src/core/init.ts';
import { geneLayout } from '../../src/core/network.ts';
import { createRng } from '../../src/core/random.ts';
import { EpisodeRunner } from '../../src/sim/episode.ts';
import { characterShape, readInputs } from '../../src/sim/sensors.ts';
import { alternates, mirrorGenome } from '../../src/core/mirror.ts';
import { mirrorFor } from '../../src/evaluate/evolution.ts';
import type { Sim } from '../../src/sim/sim.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { testSettings } from '../fixtures/settings.ts';

const biped = getCharacter('biped');
const sims: Sim[] = [];
afterEach(() => {
  for (const s of sims.splice(0)) s.dispose();
});
async function runner(settings = testSettings('biped', { seconds: 3 }), xml?: string) {
  const sim = createCharacterSim(await loadMujoco(), biped, xml);
  sims.push(sim);
  return new EpisodeRunner(sim, biped, settings);
}
const oscillating = (settings = testSettings('biped')) =>
  centerCrossingGenome(characterShape(biped, settings.controller.neurons), createRng(1), { targetPeriod: settings.controller.cpgPeriod });

/** Reflexes only, with huge weights: outputs slam between the joint limits as the body moves. */
function bangBang(settings = testSettings('biped')) {
  settings.controller.neurons = 0;
  const shape = characterShape(biped, 0);
  const g = new Float32Array(geneLayout(shape).size);
  const rng = createRng(2);
  for (let i = 0; i < g.length; i++) g[i] = rng.next() < 0.5 ? -8 : 8;
  return { settings, genome: g };
}

describe('EpisodeRunner', () => {
  it('gives the same terms when the WebAssembly heap grows in the middle of an episode', async () => {
    const mj = await loadMujoco();
    const r = await runner();
    const g = oscillating();
    const quiet = r.run(g);
    // A model without <size memory> reserves MuJoCo's default arena (about 14 MB) for its data:
    // the heap grows, and every typed-array view taken before is detached.
    const unsized = readModelXml(biped).replace(/<size memory="[^"]*"\/>/, '');
    let detached: boolean | undefined;
    let steps = 0;
    const disturbed = r.run(g, (sim) => {
      if (detached !== undefined || ++steps < 20) return;
      const buffer = sim.views.qpos.buffer;
      for (let i = 0; i < 8 && buffer.byteLength > 0; i++) sims.push(createCharacterSim(mj, biped, unsized));
      detached = buffer.byteLength === 0;
    });
    expect(detached).toBe(true);
    expect(disturbed).toEqual(quiet);
  });

  it('is deterministic: the same genome gives the same terms, bit for bit', async () => {
    const r = await runner();
    const g = oscillating();
    const a = r.run(g);
    const b = r.run(g);
    expect(b).toEqual(a);
    expect(a.terms.physicsSteps).toBeGreaterThan(0);
    expect(Number.isFinite(a.fitness)).toBe(true);
  });

  it("measures the legs' posture offset from the joint angles the network sees, and scores it only when weighted", async () => {
    const r = await runner();
    const g = oscillating();
    const sums = [0, 0, 0];
    let steps = 0;
    const { terms, fitness } = r.run(g, (_sim, _network, inputs) => {
      for (let j = 0; j < 3; j++) sums[j] += inputs[j] - inputs[j + 3]; // hip, knee, ankle: left, then right
      steps++;
    });
    expect(terms.physicsSteps).toBe(steps);
    expect(terms.postureOffset).toBeGreaterThan(0);
    expect(terms.postureOffset).toBeCloseTo(sums.reduce((a, s) => a + Math.abs(s) / steps / 3, 0), 12);
    const settings = testSettings('biped', { seconds: 3 });
    settings.fitness.symmetry = 4;
    const weighted = await runner(settings);
    const w = weighted.run(g);
    expect(w.terms).toEqual(terms);
    expect(w.fitness).toBeCloseTo(fitness / (1 + 4 * terms.postureOffset), 12);
  });

  it('refuses a symmetry weight for a character without left–right pairs', async () => {
    const monoped = getCharacter('monoped');
    const sim = createCharacterSim(await loadMujoco(), monoped);
    sims.push(sim);
    const settings = testSettings('monoped');
    settings.fitness.symmetry = 1;
    expect(() => new EpisodeRunner(sim, monoped, settings)).toThrow(/the monoped has none/);
  });

  it('multiplies the head-tilt inputs, and only them, by the tilt gain', async () => {
    const r = await runner();
    const { sim } = r;
    sim.reset();
    // The root turned 0.1 rad about an axis between x and y: the head pitched and rolled.
    const [ax, ay] = [0.6, 0.8];
    sim.views.qpos.set([Math.cos(0.05), ax * Math.sin(0.05), ay * Math.sin(0.05), 0], 3);
    sim.forward();
    const read = (tiltGain: number) => {
      const inputs = new Float64Array(r.map.inputs);
      readInputs(sim, { ...r.map, tiltGain }, inputs, new Float64Array(r.map.touchAdr.length));
      return inputs;
    };
    const one = read(1);
    const five = read(5);
    const tilt = ['gravity x', 'gravity y'].map((n) => r.map.inputNames.indexOf(n));
    for (const i of tilt) expect(Math.abs(one[i])).toBeGreaterThan(0.04);
    one.forEach((x, i) => expect(five[i]).toBe(tilt.includes(i) ? 5 * x : x));
    expect(r.map.tiltGain).toBe(1);
    const tilted = testSettings('biped');
    tilted.controller.tiltGain = 3;
    expect((await runner(tilted)).map.tiltGain).toBe(3);
  });

  it('with a turn input, tells the network which way the command turns, last: +1 left, −1 right, 0 forward', async () => {
    const plain = await runner();
    expect(plain.map.inputNames).not.toContain('turn');
    expect(plain.map.turn).toBeNaN();
    for (const [command, value] of [['left', 1], ['right', -1], ['forward', 0], ['still', 0]] as const) {
      const s = testSettings('biped', { seconds: 0.2 });
      s.controller.turnInput = true;
      s.fitness.command = command;
      const r = await runner(s);
      expect(r.map.inputs).toBe(plain.map.inputs + 1);
      expect(r.shape.inputs).toBe(r.map.inputs);
      expect(r.map.inputNames.at(-1)).toBe('turn');
      const g = centerCrossingGenome(r.shape, createRng(1), { targetPeriod: s.controller.cpgPeriod });
      const seen: number[] = [];
      r.run(g, (_sim, _network, inputs) => seen.push(inputs[inputs.length - 1]));
      expect(new Set(seen)).toEqual(new Set([value]));
    }
  });

  it.each([
    ['swap', 4],
    ['antiphase', 3],
  ] as const)('with a turn input, a controller under the %s mirror told to turn right walks the mirror image of its left turn', async (kind, neurons) => {
    const traces: Record<string, number[][]> = {};
    let genome: Float32Array | undefined;
    for (const command of ['left', 'right'] as const) {
      const s = testSettings('biped', { seconds: 2 });
      Object.assign(s.controller, { neurons, mirror: kind, reflexes: true, turnInput: true });
      s.fitness.command = command;
      const r = await runner(s);
      const mirror = mirrorFor(s, biped, r.shape)!;
      const accept = kind === 'swap' ? (g: Float32Array) => alternates(mirror, g) : undefined;
      genome ??= centerCrossingGenome(r.shape, createRng(3), { targetPeriod: 0.8, tie: (g) => void mirrorGenome(mirror, g), accept });
      const head = r.sim.id('body', 'head');
      traces[command] = [];
      r.run(genome, (sim) => traces[command].push(Array.from((sim.data.xpos as Float64Array).subarray(3 * head, 3 * head + 3))));
    }
    const [left, right] = [traces.left, traces.right];
    expect(right).toHaveLength(left.length);
    const sway = Math.max(...left.map((p) => Math.abs(p[1])));
    expect(sway).toBeGreaterThan(0.005); // it leans or turns: the mirror has something to map
    left.forEach((p, t) => {
      expect(right[t][0]).toBeCloseTo(p[0], 9);
      expect(right[t][1]).toBeCloseTo(-p[1], 9);
      expect(right[t][2]).toBeCloseTo(p[2], 9);
    });
  });

  it('with the reflex gate, switches each leg between its stance and swing reflexes on its own foot contact', async () => {
    const settings = testSettings('biped', { seconds: 3 });
    settings.controller.reflexes = true;
    const plain = await runner(settings);
    const gatedSettings = testSettings('biped', { seconds: 3 });
    gatedSettings.controller.reflexes = true;
    gatedSettings.controller.reflexGate = true;
    const gated = await runner(gatedSettings);
    const layout = geneLayout(gated.shape);
    const genome = new Float32Array(layout.size);
    genome.set(oscillating(settings));
    const rng = createRng(5);
    for (let k = 0; k < layout.reflexWeights.length; k++) genome[layout.reflexWeights.offset + k] = rng.uniform(-2, 2);
    const reflexGenes = genome.subarray(0, layout.swingReflexWeights.offset);
    // Swing rows equal to the stance rows: the gate changes nothing, bit for bit.
    genome.copyWithin(layout.swingReflexWeights.offset, layout.reflexWeights.offset, layout.swingReflexWeights.offset);
    expect(gated.run(genome).terms).toEqual(plain.run(reflexGenes).terms);
    // Other swing rows: each step's flags are the contact of the actuator's own foot before it.
    for (let k = 0; k < layout.swingReflexWeights.length; k++) genome[layout.swingReflexWeights.offset + k] = rng.uniform(-4, 4);
    const footInput = gated.map.jointAdr.length;
    const threshold = gatedSettings.fitness.contactThreshold;
    let before: number[] | undefined; // the first step's: the forces at the start, not observed
    const seen = new Set<string>();
    gated.run(genome, (_sim, network, inputs) => {
      if (before) {
        expect(Array.from(network.stance)).toEqual([before[0], before[0], before[0], before[1], before[1], before[1]]);
        seen.add(before.join(''));
      }
      before = [inputs[footInput] > threshold ? 1 : 0, inputs[footInput + 1] > threshold ? 1 : 0];
    });
    expect(seen.size, `contact states seen: ${[...seen]}`).toBeGreaterThan(1);
    expect(gated.run(genome).terms).not.toEqual(plain.run(reflexGenes).terms);
  });

  it('skips the physics for a genome whose CPG is silent, when eligibility is on', async () => {
    const silent = new Float32Array(geneLayout(characterShape(biped, 3)).size);
    const r = await runner();
    expect(r.run(silent).terms).toMatchObject({ ineligible: true, physicsSteps: 0 });
    expect(r.passesEligibility(silent)).toBe(false);
    expect(r.passesEligibility(oscillating())).toBe(true);
    const off = testSettings('biped', { seconds: 1 });
    off.controller.eligibility = false;
    const untested = await runner(off);
    expect(untested.run(silent).terms).toMatchObject({ ineligible: false, physicsSteps: 100 });
    expect(untested.passesEligibility(silent)).toBe(true);
  });

  it('a bang-bang genome at the actuator limits stays finite and physical', async () => {
    const { settings, genome } = bangBang(testSettings('biped', { seconds: 10 }));
    const { terms, fitness } = (await runner(settings)).run(genome);
    expect(Number.isFinite(fitness)).toBe(true);
    expect(terms.unstable).toBe('');
    // stepPeriod alone is NaN by definition when fewer than two steps were made.
    for (const [k, v] of Object.entries(terms)) if (k !== 'stepPeriod' && typeof v === 'number') expect(Number.isFinite(v), k).toBe(true);
  });

  it('a model with deliberately bad settings ends unstable, in the penalty state, with MuJoCo’s warning, never NaN', async () => {
    // A huge time step with no damping and no armature: the integrator blows up.
    const xml = readModelXml(biped)
      .replace(/timestep="[^"]*"/, 'timestep="0.2"')
      .replace(/integrator="[^"]*"/, 'integrator="Euler"')
      .replace(/armature="[^"]*"/g, 'armature="0"')
      .replace(/damping="[^"]*"/g, 'damping="0"');
    const { settings, genome } = bangBang(testSettings('biped', { seconds: 10 }));
    const { terms, fitness } = (await runner(settings, xml)).run(genome);
    expect(terms.unstable).not.toBe('');
    expect(fitness).toBe(0);
    expect(terms.penaltyTime).toBeGreaterThan(0);
    expect(terms.duration).toBeLessThan(10);
  });

  it('reports MuJoCo’s own warning when MuJoCo itself catches the instability', async () => {
    // With the speed guard lifted, the blow-up reaches MuJoCo, which warns and resets the state.
    const xml = readModelXml(biped).replace(/timestep="[^"]*"/, 'timestep="0.2"').replace(/integrator="[^"]*"/, 'integrator="Euler"').replace(/armature="[^"]*"/g, 'armature="0"').replace(/damping="[^"]*"/g, 'damping="0"');
    const { settings, genome } = bangBang(testSettings('biped', { seconds: 10 }));
    const sim = createCharacterSim(await loadMujoco(), biped, xml);
    sims.push(sim);
    const { terms, fitness } = new EpisodeRunner(sim, { ...biped, maxJointSpeed: Number.MAX_VALUE }, settings).run(genome);
    expect(terms.unstable).toMatch(/^MuJoCo warning BAD|^non-finite/);
    expect(fitness).toBe(0);
  });

  it('ends a fallen episode after the grace period', async () => {
    const settings = testSettings('biped', { seconds: 10 });
    settings.controller.eligibility = false;
    settings.episode.fallGrace = 0.5;
    // All outputs at −1 folds the legs: the biped drops.
    const shape = characterShape(biped, 0);
    settings.controller.neurons = 0;
    const layout = geneLayout(shape);
    const g = new Float32Array(layout.size);
    g.fill(-4, layout.outputBiases.offset);
    const { terms } = (await runner(settings)).run(g);
    expect(terms.fell).toBe(true);
    expect(terms.duration).toBeLessThan(5);
  });
});
