import { afterAll, describe, expect, it } from 'vitest';
import { nodeCharacterSource } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { evolve, type EvolutionResult } from '../../src/evaluate/evolution.ts';
import { InlineEvaluator } from '../../src/evaluate/inline.ts';
import { NodeWorkerPool } from '../../src/evaluate/node-pool.ts';
import type { Evaluator } from '../../src/evaluate/types.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { testSettings } from '../fixtures/settings.ts';

const settings = testSettings('monoped', { seed: 11, population: 12, generations: 3, seconds: 2 });

const evaluators: Evaluator[] = [];
afterAll(async () => {
  for (const e of evaluators) await e.close();
});

async function runWith(workers: number): Promise<EvolutionResult> {
  const evaluator = workers === 0 ? new InlineEvaluator(await loadMujoco(), nodeCharacterSource) : new NodeWorkerPool({ workers });
  evaluators.push(evaluator);
  return evolve(settings, getCharacter('monoped'), evaluator);
}

/** Everything that must not depend on the number of workers, as exact bits. */
function fingerprint(r: EvolutionResult) {
  return {
    history: r.history,
    best: { genome: Array.from(r.best.genome), fitness: r.best.fitness, terms: r.best.terms },
    population: r.state.population.map((g) => Array.from(g)),
    fitness: Array.from(r.state.fitness),
    stepSize: r.state.stepSize,
    rng: r.state.rng,
    physicsSteps: r.stats.physicsSteps,
  };
}

describe('determinism across worker counts', () => {
  it('gives bit-identical populations and fitness for 0, 1, 2 and 4 workers', async () => {
    const reference = fingerprint(await runWith(0));
    expect(reference.history).toHaveLength(4);
    expect(reference.fitness.some((f) => f > 0)).toBe(true);
    for (const workers of [1, 2, 4]) expect(fingerprint(await runWith(workers)), `${workers} workers`).toEqual(reference);
  });
});
