import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { nodeCharacterSource } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { CostMemory, genomeKey } from '../../src/evaluate/costs.ts';
import { evolve } from '../../src/evaluate/evolution.ts';
import { InlineEvaluator } from '../../src/evaluate/inline.ts';
import { scheduleBatches } from '../../src/evaluate/protocol.ts';
import type { Evaluator, Individual } from '../../src/evaluate/types.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { testSettings } from '../fixtures/settings.ts';

const individual = (id: number, cost?: number): Individual => ({ id, genome: Float32Array.of(id), cost });

describe('scheduleBatches', () => {
  it('queues every individual once, the costliest first, unknown costs before known ones, ties in the given order', () => {
    fc.assert(
      fc.property(fc.array(fc.option(fc.nat(2000), { nil: undefined }), { maxLength: 60 }), fc.integer({ min: 1, max: 70 }), (costs, count) => {
        const individuals = costs.map((c, id) => individual(id, c));
        const batches = scheduleBatches(individuals, count);
        expect(batches.length).toBeLessThanOrEqual(Math.max(1, count));
        expect(batches.every((b) => b.length > 0)).toBe(true);
        expect(batches.flat().map((i) => i.id).sort((a, b) => a - b)).toEqual(individuals.map((i) => i.id));
        // The k-th item of every batch is queued before the (k + 1)-th of any: read in that order, costs never rise.
        const rounds = Array.from({ length: Math.max(0, ...batches.map((b) => b.length)) }, (_, k) => batches.flatMap((b) => (b[k] ? [b[k]] : [])));
        const order = rounds.flat();
        for (let i = 1; i < order.length; i++) {
          const [a, b] = [order[i - 1].cost ?? Infinity, order[i].cost ?? Infinity];
          expect(a).toBeGreaterThanOrEqual(b);
          if (a === b) expect(order[i - 1].id).toBeLessThan(order[i].id);
        }
      }),
    );
  });

  it('leaves the caller’s array as it was', () => {
    const individuals = [individual(0, 1), individual(1, 5), individual(2, 3)];
    scheduleBatches(individuals, 2);
    expect(individuals.map((i) => i.id)).toEqual([0, 1, 2]);
  });
});

describe('CostMemory', () => {
  it('hints a genome’s own cost, else its parent’s, and forgets all but the population', () => {
    const [a, b, child] = [Float32Array.of(1, 2), Float32Array.of(1, 3), Float32Array.of(1, 2.5)];
    const memory = new CostMemory();
    memory.record([a, b], [100, 1000]);
    expect(memory.hint(Float32Array.from(a))).toBe(100); // a copy: keyed by the bits, not the array
    expect(memory.hint(child, b)).toBe(1000);
    expect(memory.hint(child)).toBeUndefined();
    memory.record([child], [NaN]); // a failed evaluation is not a cost
    expect(memory.hint(child)).toBeUndefined();
    memory.retain([b]);
    expect(memory.hint(a)).toBeUndefined();
    expect(memory.hint(b)).toBe(1000);
  });

  it('keys genomes by their bits', () => {
    expect(genomeKey(Float32Array.of(0, 1))).not.toBe(genomeKey(Float32Array.of(1, 0)));
    expect(genomeKey(Float32Array.of(0.1, 0.2).subarray(1))).toBe(genomeKey(Float32Array.of(0.2)));
  });
});

describe('a run’s scheduling hints', () => {
  it('gives every child its parent’s cost from generation 1 on, and none to generation 0', async () => {
    const inline = new InlineEvaluator(await loadMujoco(), nodeCharacterSource);
    const calls: { costs: (number | undefined)[]; steps: number[] }[] = [];
    const recording: Evaluator = {
      workers: 0,
      async evaluate(settings, individuals, conditions) {
        const results = await inline.evaluate(settings, individuals, conditions);
        calls.push({ costs: individuals.map((i) => i.cost), steps: results.map((r) => r.steps) });
        return results;
      },
      close: () => inline.close(),
    };
    try {
      await evolve(testSettings('monoped', { seed: 5, population: 8, generations: 3, seconds: 2 }), getCharacter('monoped'), recording);
    } finally {
      await recording.close();
    }
    expect(calls).toHaveLength(4);
    expect(calls[0].costs.every((c) => c === undefined)).toBe(true);
    for (let g = 1; g < calls.length; g++) {
      const earlier = new Set(calls.slice(0, g).flatMap((c) => c.steps));
      for (const cost of calls[g].costs) expect(earlier.has(cost!)).toBe(true);
    }
    // Episodes end at falls, so the hints are not all one number: they can order a queue.
    expect(new Set(calls.flatMap((c) => c.steps)).size).toBeGreaterThan(1);
  });
});
