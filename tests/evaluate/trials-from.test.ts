import { afterAll, describe, expect, it } from 'vitest';
import { createCharacterSim } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { cloneSettings } from '../../src/core/settings.ts';
import { conditionsAt, evaluationSettingsAt } from '../../src/evaluate/evolution.ts';
import { Network } from '../../src/core/network.ts';
import { EpisodeRunner } from '../../src/sim/episode.ts';
import { writeStance } from '../../src/sim/sensors.ts';
import type { Sim } from '../../src/sim/sim.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { evolvedAlike } from '../fixtures/evolved-alike.ts';
import { shippedRun } from '../fixtures/shipped.ts';
import { testSettings } from '../fixtures/settings.ts';

const sims: Sim[] = [];
afterAll(() => sims.forEach((s) => s.dispose()));

/** A monoped Sim of its own, freed after the file's tests. */
async function monopedSim() {
  const spec = getCharacter('monoped');
  const sim = createCharacterSim(await loadMujoco(), spec);
  sims.push(sim);
  return { spec, sim };
}

function curriculum() {
  const s = testSettings('monoped', { seed: 5, population: 6, generations: 3, seconds: 1 });
  s.evolution.trials = 2;
  s.evolution.trialsFrom = 2;
  return s;
}

describe('disturbed trials from a later generation', () => {
  it('evaluates the nominal episode alone before trialsFrom, every trial from then on', () => {
    const s = curriculum();
    expect([0, 1, 2, 3].map((g) => evaluationSettingsAt(s, g).evolution.trials)).toEqual([1, 1, 2, 2]);
    expect(evaluationSettingsAt(s, 0).fitness).toBe(s.fitness);
    s.evolution.trialsFrom = 0;
    expect(evaluationSettingsAt(s, 0)).toBe(s);
  });

  it('scores symmetry from symmetryFrom on, the parents rescored then, alike with workers', async () => {
    const s = testSettings('biped', { seed: 2, population: 6, generations: 3, seconds: 1 });
    s.fitness.symmetry = 2;
    s.evolution.symmetryFrom = 2;
    expect([0, 1, 2, 3].map((g) => evaluationSettingsAt(s, g).fitness.symmetry)).toEqual([0, 0, 2, 2]);
    expect(evaluationSettingsAt(s, 0).evolution).toBe(s.evolution);
    expect(evaluationSettingsAt(s, 2)).toBe(s);
    const a = await evolvedAlike(s);
    // 6 initial + 3 × 6 offspring + one rescoring of the 6 parents, at generation 2.
    expect(a.stats.evaluations).toBe(6 + 3 * 6 + 6);
    const spec = getCharacter('biped');
    const sim = createCharacterSim(await loadMujoco(), spec);
    sims.push(sim);
    const best = new EpisodeRunner(sim, spec, s).evaluate(a.best.genome);
    expect(best.fitness).toBe(a.best.fitness);
    expect(best.terms.postureOffset).toBeGreaterThan(0);
  }, 240_000);

  it('rescores the parents once the trials begin; the best is scored over every trial, alike with workers', async () => {
    const a = await evolvedAlike(curriculum());
    // 6 initial + 3 × 6 offspring + one rescoring of the 6 parents, at generation 2.
    expect(a.stats.evaluations).toBe(6 + 3 * 6 + 6);

    const { spec, sim } = await monopedSim();
    const runner = new EpisodeRunner(sim, spec, curriculum());
    expect(runner.trialStarts).toHaveLength(1);
    const best = runner.evaluate(a.best.genome);
    expect(best.fitness).toBe(a.best.fitness);
    // The steps count every trial's, not only the nominal episode's the terms describe.
    expect(best.steps).toBe(best.terms.physicsSteps + runner.run(a.best.genome, undefined, runner.trialStarts[0], true).steps);
    expect(best.steps).toBeGreaterThan(best.terms.physicsSteps);
  }, 240_000);

  it('draws fresh disturbed starts every generation with trialsResample, the parents scored on them too', async () => {
    const s = curriculum();
    s.evolution.trialsResample = 1;
    expect([0, 1, 2, 3].map((g) => conditionsAt(s, g).trialSeries)).toEqual([0, 0, 3, 4]);
    const every3 = { ...s, evolution: { ...s.evolution, trialsResample: 3 } };
    expect([1, 2, 3, 5, 6, 9].map((g) => conditionsAt(every3, g).trialSeries)).toEqual([0, 1, 2, 2, 3, 4]);
    const a = await evolvedAlike(s);
    // 6 initial + 3 × 6 offspring + the parents rescored at generations 2 and 3.
    expect(a.stats.evaluations).toBe(6 + 3 * 6 + 2 * 6);

    const { spec, sim } = await monopedSim();
    const runner = new EpisodeRunner(sim, spec, s);
    expect(runner.trialStartsOf(4)).not.toEqual(runner.trialStartsOf(3));
    expect(runner.trialStartsOf(0)).toEqual(runner.trialStarts);
    // The best is scored on the last generation's series.
    expect(runner.evaluate(a.best.genome, 0, 4).fitness).toBe(a.best.fitness);
  }, 240_000);

  it('trains on shoves `trialScale` times the test\'s, in the same directions; the validation keeps the test\'s', async () => {
    const { spec, sim } = await monopedSim();
    const s = curriculum();
    s.evolution.trials = 3;
    const plain = new EpisodeRunner(sim, spec, s);
    const harder = new EpisodeRunner(sim, spec, { ...s, evolution: { ...s.evolution, trialScale: 1.5 } });
    for (const series of [0, 7]) {
      expect(plain.trialStartsOf(series)).toHaveLength(2); // the trials beside the nominal one
      plain.trialStartsOf(series).forEach((start, i) => {
        expect(Array.from(start.jointOffsets!).some((o) => o !== 0) && start.push!.some((p) => p !== 0)).toBe(true);
        const hard = harder.trialStartsOf(series)[i];
        Array.from(start.jointOffsets!).forEach((o, k) => expect(hard.jointOffsets![k]).toBeCloseTo(1.5 * o, 12));
        start.push!.forEach((p, k) => expect(hard.push![k]).toBeCloseTo(1.5 * p, 12));
      });
    }
    expect(harder.trialStartsOf('validation')).toEqual(plain.trialStartsOf('validation'));
  });

  it("scores the mean of the trials, or with trial-score 'worst' the least of them", async () => {
    const file = shippedRun('monoped');
    const { spec, sim } = await monopedSim();
    const s = structuredClone(file.settings);
    s.evolution.trials = 4;
    const mean = new EpisodeRunner(sim, spec, s);
    const worst = new EpisodeRunner(sim, spec, { ...s, evolution: { ...s.evolution, trialScore: 'worst' } });
    const genome = file.best.genome;
    for (const series of [0, 3]) {
      const scores = [mean.run(genome).fitness, ...mean.trialStartsOf(series).map((start) => mean.run(genome, undefined, start).fitness)];
      // The shipped hopper falls from some disturbed starts: the two rules differ.
      expect(new Set(scores).size).toBeGreaterThan(1);
      expect(mean.evaluate(genome, 0, series).fitness).toBe(scores.reduce((a, b) => a + b) / scores.length);
      expect(worst.evaluate(genome, 0, series).fitness).toBe(Math.min(...scores));
    }
  });
});

describe('pushes during the disturbed training trials', () => {
  function pushed(pushes: number) {
    const s = curriculum();
    s.evolution.trials = 3;
    s.evolution.trialPushes = pushes;
    return s;
  }

  it('gives each training trial its pushes within their windows, the start unchanged; the validation none', async () => {
    const { spec, sim } = await monopedSim();
    const plain = new EpisodeRunner(sim, spec, pushed(0));
    const runner = new EpisodeRunner(sim, spec, pushed(3));
    const steps = Math.round(1 / sim.timestep);
    for (const series of [0, 7]) {
      const starts = runner.trialStartsOf(series);
      starts.forEach((start, i) => {
        const { gaitPushes, ...rest } = start;
        expect(rest).toEqual(plain.trialStartsOf(series)[i]);
        expect(gaitPushes).toHaveLength(3);
        gaitPushes!.forEach(({ step, velocity }, k) => {
          expect(step).toBeGreaterThanOrEqual(Math.floor((k + 0.5) * (steps / 4)));
          expect(step).toBeLessThan((k + 1.5) * (steps / 4));
          expect(Math.hypot(...velocity)).toBeCloseTo(0.2, 12);
          expect(velocity[2]).toBe(0);
        });
      });
      expect(starts[0].gaitPushes).not.toEqual(starts[1].gaitPushes);
    }
    expect(runner.trialStartsOf(0)).not.toEqual(runner.trialStartsOf(7));
    expect(runner.trialStartsOf('validation')).toEqual(plain.trialStartsOf('validation'));
  });

  it('with trial pairs, reverses every second training start and its pushes; the others and the validation unchanged', async () => {
    const { spec, sim } = await monopedSim();
    const unpaired = pushed(2);
    unpaired.evolution.trials = 5;
    const paired = cloneSettings(unpaired);
    paired.evolution.trialPairs = true;
    const plain = new EpisodeRunner(sim, spec, unpaired);
    const runner = new EpisodeRunner(sim, spec, paired);
    const reversed = (v: readonly number[]) => v.map((x) => -x);
    for (const series of [0, 7]) {
      const starts = runner.trialStartsOf(series);
      const drawn = plain.trialStartsOf(series);
      expect(starts).toHaveLength(4);
      expect(starts[0]).toEqual(drawn[0]);
      expect(starts[2]).toEqual(drawn[2]);
      for (const i of [1, 3]) {
        const [first, second] = [starts[i - 1], starts[i]];
        expect(second.jointOffsets).toEqual(first.jointOffsets);
        expect(second.push).toEqual(reversed(first.push!));
        expect(second.gaitPushes!.map((p) => p.step)).toEqual(first.gaitPushes!.map((p) => p.step));
        expect(second.gaitPushes!.map((p) => p.velocity)).toEqual(first.gaitPushes!.map((p) => reversed(p.velocity)));
      }
    }
    expect(runner.trialStartsOf('validation')).toEqual(plain.trialStartsOf('validation'));
  });

  it('adds the push to the root velocity just before its step: the episode is the same until then, another after', async () => {
    const file = shippedRun('monoped');
    const { spec, sim } = await monopedSim();
    const runner = new EpisodeRunner(sim, spec, file.settings);
    const genome = file.best.genome;
    const trace = (perturbation?: { gaitPushes: { step: number; velocity: [number, number, number] }[] }) => {
      const rows: number[][] = [];
      runner.run(genome, (s) => rows.push(Array.from(s.views.qvel.subarray(0, 3))), perturbation);
      return rows;
    };
    const velocity: [number, number, number] = [0, 0.2, 0];
    const free = trace();
    const pushedOnce = trace({ gaitPushes: [{ step: 300, velocity }] });
    expect(pushedOnce.slice(0, 300)).toEqual(free.slice(0, 300));
    expect(pushedOnce[300]).not.toEqual(free[300]);
    // The hopper is in the air or on its foot for the step: the push shows as about 0.2 m/s sideways.
    expect(pushedOnce[300][1] - free[300][1]).toBeGreaterThan(0.1);
    expect(() => runner.run(genome, undefined, { gaitPushes: [{ step: 5, velocity }, { step: 5, velocity }] })).toThrow(/after the previous push/);
  });

  it('evolves alike inline and on 2 workers', async () => {
    const s = pushed(2);
    s.evolution.trialsResample = 1;
    const a = await evolvedAlike(s);
    const { spec, sim } = await monopedSim();
    const runner = new EpisodeRunner(sim, spec, s);
    // The best is scored on the last generation's series, pushes and all, and they count.
    expect(runner.evaluate(a.best.genome, 0, 4).fitness).toBe(a.best.fitness);
    const unpushed = new EpisodeRunner(sim, spec, pushed(0));
    expect(unpushed.evaluate(a.best.genome, 0, 4).fitness).not.toBe(a.best.fitness);
  }, 240_000);
});

describe('a CPG lead in the disturbed training trials', () => {
  function led(lead: number) {
    const s = curriculum();
    s.evolution.trials = 4;
    s.evolution.trialCpgLead = lead;
    return s;
  }

  it('gives each training trial a lead below the setting, the start otherwise unchanged; the validation none', async () => {
    const { spec, sim } = await monopedSim();
    const plain = new EpisodeRunner(sim, spec, led(0));
    const runner = new EpisodeRunner(sim, spec, led(0.8));
    for (const series of [0, 7]) {
      const starts = runner.trialStartsOf(series);
      starts.forEach((start, i) => {
        const { cpgLead, ...rest } = start;
        expect(rest).toEqual(plain.trialStartsOf(series)[i]);
        expect(cpgLead).toBeGreaterThanOrEqual(0);
        expect(cpgLead).toBeLessThan(0.8);
      });
      expect(new Set(starts.map((s) => s.cpgLead)).size).toBe(3);
      expect(plain.trialStartsOf(series).every((s) => s.cpgLead === undefined)).toBe(true);
    }
    expect(runner.trialStartsOf('validation')).toEqual(plain.trialStartsOf('validation'));
  });

  it('runs the CPG ahead on the standing body before the first step; a lead of 0 changes nothing', async () => {
    const file = shippedRun('monoped');
    const { spec, sim } = await monopedSim();
    const runner = new EpisodeRunner(sim, spec, file.settings);
    const genome = file.best.genome;
    const dt = sim.timestep;
    const standing = runner.start(genome);
    const inputs = Float64Array.from(standing.inputs);
    const forces = Float64Array.from(standing.footForces);
    const lead = 0.25;
    const episode = runner.start(genome, { cpgLead: lead });
    // The body is where the nominal start leaves it: only the CPG has moved on.
    expect(Array.from(episode.inputs)).toEqual(Array.from(inputs));
    episode.step();
    const network = new Network(runner.shape, genome);
    writeStance(runner.map, forces, file.settings.fitness.contactThreshold, network.stance);
    for (let i = 0; i <= Math.round(lead / dt); i++) network.step(inputs, dt);
    expect(Array.from(episode.network.outputs)).toEqual(Array.from(network.outputs));
    expect(runner.run(genome, undefined, { cpgLead: 0 })).toEqual(runner.run(genome));
    expect(runner.run(genome, undefined, { cpgLead: lead }).fitness).not.toBe(runner.run(genome).fitness);
    for (const cpgLead of [-1, NaN]) expect(() => runner.start(genome, { cpgLead })).toThrow(/CPG lead must be a time/);
  });
});
