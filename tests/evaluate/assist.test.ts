import { afterAll, describe, expect, it } from 'vitest';
import { createCharacterSim, nodeCharacterSource } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { assistAt, continueRun, EvolutionRun, evolve } from '../../src/evaluate/evolution.ts';
import { InlineEvaluator } from '../../src/evaluate/inline.ts';
import { NodeWorkerPool } from '../../src/evaluate/node-pool.ts';
import { EpisodeRunner } from '../../src/sim/episode.ts';
import type { Sim } from '../../src/sim/sim.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { testSettings } from '../fixtures/settings.ts';

const sims: Sim[] = [];
afterAll(() => sims.forEach((s) => s.dispose()));

function assisted(generations = 3) {
  const s = testSettings('monoped', { seed: 4, population: 6, generations, seconds: 1 });
  s.evolution.assist = 0.6;
  s.evolution.assistGenerations = 2;
  return s;
}

describe('the assist', () => {
  it('fades linearly to none', () => {
    const s = assisted();
    expect([0, 1, 2, 3].map((g) => assistAt(s, g))).toEqual([0.6, 0.3, 0, 0]);
    s.evolution.assist = 0;
    expect(assistAt(s, 0)).toBe(0);
  });

  it('holds the body up: full assist takes the weight off the feet', async () => {
    const spec = getCharacter('biped');
    const sim = createCharacterSim(await loadMujoco(), spec);
    sims.push(sim);
    const settings = testSettings('biped', { seconds: 1 });
    settings.controller.eligibility = false;
    const runner = new EpisodeRunner(sim, spec, settings);
    const genome = new Float32Array(81); // the biped, 3 CPG neurons: silent, it holds its pose
    const load = (assist: number) => {
      const e = runner.start(genome, assist ? { assist } : undefined);
      for (let i = 0; i < 50; i++) e.step();
      return e.footForces.reduce((a, b) => a + b, 0);
    };
    expect(load(0)).toBeGreaterThan(0.8);
    expect(load(1)).toBeLessThan(0.05);
  });

  it('leaves the best of an ended assist scored without help, the same with workers and resumed', async () => {
    const mj = await loadMujoco();
    const spec = getCharacter('monoped');
    const inline = new InlineEvaluator(mj, nodeCharacterSource);
    const a = await evolve(assisted(), spec, inline);
    const pool = new NodeWorkerPool({ workers: 2 });
    const b = await evolve(assisted(), spec, pool);
    await pool.close();
    expect(b.best).toEqual(a.best);
    expect(b.state).toEqual(a.state);
    // Rescored parents count as evaluations: 6 + 3 × 6 offspring + 2 rescorings of 6 (generations 1 and 2).
    expect(a.stats.evaluations).toBe(6 + 3 * 6 + 2 * 6);

    const sim = createCharacterSim(mj, spec);
    sims.push(sim);
    expect(new EpisodeRunner(sim, spec, assisted()).evaluate(a.best.genome).fitness).toBe(a.best.fitness);

    const first = await EvolutionRun.start(assisted(), spec, inline);
    await first.next();
    const saved = first.result([]);
    const resumed = await continueRun(EvolutionRun.resume(structuredClone(saved), spec, inline));
    await inline.close();
    expect(resumed.best).toEqual(a.best);
    expect(resumed.state).toEqual(a.state);
  }, 240_000);
});
