/**
 * A long run: 1 000 generations of the monoped on a worker. Memory stays flat after warm-up,
 * and every MuJoCo handle made is freed exactly once.
 */
import { describe, expect, it } from 'vitest';
import { nodeCharacterSource } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { EvolutionRun } from '../../src/evaluate/evolution.ts';
import { InlineEvaluator } from '../../src/evaluate/inline.ts';
import { NodeWorkerPool } from '../../src/evaluate/node-pool.ts';
import { handleCounts, loadMujoco } from '../../wasm/mujoco.ts';
import { testSettings } from '../fixtures/settings.ts';

const GENERATIONS = 1000;

describe('a long run', () => {
  it(`keeps a worker's heap and WebAssembly memory flat over ${GENERATIONS} generations`, async () => {
    const settings = testSettings('monoped', { seed: 2, population: 6, generations: GENERATIONS, seconds: 0.5 });
    settings.evolution.stallWindow = GENERATIONS; // run them all
    const pool = new NodeWorkerPool({ workers: 1 });
    const samples: { generation: number; wasm: number; js: number }[] = [];
    try {
      const run = await EvolutionRun.start(settings, getCharacter('monoped'), pool);
      while (run.stopReasons().length === 0) {
        const { generation } = await run.next();
        if (generation % 100 === 0) {
          const m = await pool.memory();
          samples.push({ generation, wasm: m.wasmHeapBytes, js: m.jsHeapUsed });
          expect(m.handles.live).toBe(2); // one Sim: its MjModel and its MjData
        }
      }
      expect(run.history).toHaveLength(GENERATIONS + 1);
    } finally {
      await pool.close();
    }
    const warm = samples[1]; // after 200 generations
    const last = samples[samples.length - 1];
    console.log(`worker memory at generation ${warm.generation}: wasm ${warm.wasm} B, JS heap ${warm.js} B; at ${last.generation}: wasm ${last.wasm} B, JS heap ${last.js} B`);
    expect(last.wasm).toBeLessThanOrEqual(warm.wasm * 1.05);
    expect(last.js).toBeLessThanOrEqual(warm.js * 1.05);
  }, 240_000);

  it('frees every MjModel and MjData it made, exactly once', async () => {
    const before = handleCounts();
    const evaluator = new InlineEvaluator(await loadMujoco(), nodeCharacterSource);
    const settings = testSettings('biped', { population: 4, generations: 1 });
    await evaluator.evaluate(settings, [{ id: 0, genome: new Float32Array(81) }]);
    await evaluator.evaluate({ ...settings, character: 'quadruped' }, [{ id: 0, genome: new Float32Array(136) }]);
    expect(handleCounts().live - before.live).toBe(4);
    await evaluator.close();
    await evaluator.close();
    const after = handleCounts();
    expect(after.live).toBe(before.live);
    expect(after.created - before.created).toBe(4);
    expect(after.deleted - before.deleted).toBe(4);
  });
});
