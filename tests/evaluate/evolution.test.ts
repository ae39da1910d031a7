import { describe, expect, it } from 'vitest';
import { createCharacterSim, nodeCharacterSource } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { evolve } from '../../src/evaluate/evolution.ts';
import { InlineEvaluator } from '../../src/evaluate/inline.ts';
import { EpisodeRunner } from '../../src/sim/episode.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { testSettings } from '../fixtures/settings.ts';

describe('a short real evolution', () => {
  it('never loses its best, and the best replays to the same terms', async () => {
    const mj = await loadMujoco();
    const settings = testSettings('biped', { seed: 3, population: 16, generations: 5, seconds: 3 });
    const evaluator = new InlineEvaluator(mj, nodeCharacterSource);
    const generations: number[] = [];
    const result = await evolve(settings, getCharacter('biped'), evaluator, { onGeneration: (p) => generations.push(p.generation) });
    await evaluator.close();

    expect(generations).toEqual([0, 1, 2, 3, 4, 5]);
    expect(result.stopReasons.map((r) => r.reason)).toContain('maxGenerations');
    for (let g = 1; g < result.history.length; g++) expect(result.history[g].best).toBeGreaterThanOrEqual(result.history[g - 1].best);
    expect(result.best.fitness).toBe(result.history[result.history.length - 1].best);
    expect(result.stats.evaluations).toBe(16 * 6);
    expect(result.stats.physicsSteps).toBeGreaterThan(0);

    // The best replays exactly, bit for bit, in a fresh Sim.
    const spec = getCharacter('biped');
    const sim = createCharacterSim(mj, spec);
    try {
      const replay = new EpisodeRunner(sim, spec, settings).run(result.best.genome);
      expect(replay.fitness).toBe(result.best.fitness);
      expect(replay.terms).toEqual(result.best.terms);
    } finally {
      sim.dispose();
    }
  });
});
