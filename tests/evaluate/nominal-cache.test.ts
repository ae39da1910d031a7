import { describe, expect, it } from 'vitest';
import { nodeCharacterSource } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { emptyTerms } from '../../src/core/fitness.ts';
import { evolve } from '../../src/evaluate/evolution.ts';
import { InlineEvaluator } from '../../src/evaluate/inline.ts';
import { NominalCache } from '../../src/evaluate/nominal-cache.ts';
import type { Settings } from '../../src/core/settings.ts';
import type { Conditions, Evaluation, Individual } from '../../src/evaluate/types.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { evolvedAlike } from '../fixtures/evolved-alike.ts';
import { testSettings } from '../fixtures/settings.ts';

const genome = (x: number) => Float32Array.of(x, -x, 0.5);
const evaluation = (id: number, sumZ: number, failed?: string): Evaluation => ({ id, fitness: sumZ, terms: emptyTerms({ sumZ }), steps: 10, ...(failed ? { failed } : {}) });

/** What `evaluate` hands on to the evaluator: each individual, with the nominal terms it was given. */
async function hinted(cache: NominalCache, settings: Settings, individuals: Individual[], conditions: Conditions = {}): Promise<Individual[]> {
  let seen: Individual[] = [];
  await cache.evaluate(settings, individuals, conditions, async (given) => {
    seen = given;
    return given.map((ind) => evaluation(ind.id, ind.nominal?.sumZ ?? 0, 'not kept'));
  });
  return seen;
}

/** `evaluate` with these results, by individual. */
const evaluated = (cache: NominalCache, settings: Settings, individuals: Individual[], results: Evaluation[]) => cache.evaluate(settings, individuals, {}, async () => results);

describe('NominalCache', () => {
  it('knows a nominal episode again by its genome bits, settings and assist, and nothing else', async () => {
    const cache = new NominalCache();
    const s = testSettings('monoped');
    const [a, b] = [{ id: 0, genome: genome(1) }, { id: 1, genome: genome(2) }];
    expect(await hinted(cache, s, [a, b])).toEqual([a, b]);
    await evaluated(cache, s, [a, b], [evaluation(0, 3), evaluation(1, 4, 'a worker crashed')]);
    expect(cache.size).toBe(1);
    // The same genes in another array, and another series of disturbed starts or trial count: known.
    const again = await hinted(cache, { ...s, evolution: { ...s.evolution, trials: 3 } }, [{ id: 7, genome: Float32Array.from(genome(1)) }, b], { trialSeries: 4 });
    expect(again[0].nominal?.sumZ).toBe(3);
    expect(again[1].nominal).toBeUndefined(); // its evaluation failed
    // Another episode setting, another assist, other genes: unknown.
    expect((await hinted(cache, { ...s, fitness: { ...s.fitness, eta: 0.02 } }, [a]))[0].nominal).toBeUndefined();
    expect((await hinted(cache, s, [a], { assist: 0.1 }))[0].nominal).toBeUndefined();
    expect((await hinted(cache, s, [{ id: 0, genome: genome(1.0000001) }]))[0].nominal).toBeUndefined();
  });

  it('forgets the least recently used first, beyond its capacity', async () => {
    const cache = new NominalCache(2);
    const s = testSettings('monoped');
    const inds = [1, 2, 3].map((x, id) => ({ id, genome: genome(x) }));
    await evaluated(cache, s, inds.slice(0, 2), [evaluation(0, 1), evaluation(1, 2)]);
    await hinted(cache, s, [inds[0]]); // used: now the newest
    await evaluated(cache, s, [inds[2]], [evaluation(2, 3)]);
    expect(cache.size).toBe(2);
    expect((await hinted(cache, s, inds)).map((i) => i.nominal?.sumZ)).toEqual([1, undefined, 3]);
  });

  it('leaves a run with fresh disturbed starts as it was, bit for bit, with fewer physics steps', async () => {
    const s = testSettings('monoped', { seed: 3, population: 6, generations: 4, seconds: 1 });
    s.evolution.trials = 2;
    s.evolution.trialsResample = 1;
    const spec = getCharacter('monoped');
    const mj = await loadMujoco();
    const run = async (nominalCapacity?: number) => {
      const evaluator = new InlineEvaluator(mj, nodeCharacterSource, { nominalCapacity });
      const r = await evolve(s, spec, evaluator);
      await evaluator.close();
      return r;
    };
    const [uncached, cached] = [await run(0), await run()];
    expect(cached.history).toEqual(uncached.history);
    expect(cached.best).toEqual(uncached.best);
    expect(cached.state).toEqual(uncached.state);
    expect(cached.stats.evaluations).toBe(uncached.stats.evaluations);
    expect(cached.stats.physicsSteps).toBeLessThan(uncached.stats.physicsSteps);
    // And alike on 2 workers, whose pool keeps its own cache.
    expect((await evolvedAlike(s)).stats.physicsSteps).toBe(cached.stats.physicsSteps);
  }, 240_000);
});
