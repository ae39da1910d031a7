import { existsSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { nodeCharacterSource } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { evolve, type EvolutionResult } from '../../src/evaluate/evolution.ts';
import { InlineEvaluator } from '../../src/evaluate/inline.ts';
import { NodeWorkerPool } from '../../src/evaluate/node-pool.ts';
import { failingEvaluator } from '../fixtures/failing-evaluator.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { testSettings } from '../fixtures/settings.ts';

const settings = testSettings('monoped', { seed: 4, population: 10, generations: 2, seconds: 1 });

const fingerprint = (r: EvolutionResult) => ({
  history: r.history,
  population: r.state.population.map((g) => Array.from(g)),
  fitness: Array.from(r.state.fitness),
  best: r.best,
});

let reference: ReturnType<typeof fingerprint>;
beforeAll(async () => {
  const inline = new InlineEvaluator(await loadMujoco(), nodeCharacterSource);
  reference = fingerprint(await evolve(settings, getCharacter('monoped'), inline));
  await inline.close();
});

describe('worker faults', () => {
  const dir = mkdtempSync(join(tmpdir(), 'evogait-faults-'));
  const script = fileURLToPath(new URL('../fixtures/faulty-worker.mjs', import.meta.url));

  for (const fault of ['exit', 'throw', 'hang'] as const) {
    it(`a worker that ${fault === 'exit' ? 'dies' : fault === 'throw' ? 'throws' : 'hangs past its deadline'} mid-generation changes nothing`, async () => {
      process.env.EVOGAIT_FAULT = fault;
      process.env.EVOGAIT_FAULT_MARKER = join(dir, fault);
      const pool = new NodeWorkerPool({ workers: 2, script, deadlineMs: fault === 'hang' ? 3000 : 0 });
      try {
        const failures: number[] = [];
        const result = await evolve(settings, getCharacter('monoped'), pool, { onGeneration: (p) => failures.push(p.failed) });
        expect(existsSync(join(dir, fault)), 'the fault was injected').toBe(true);
        expect(failures.every((f) => f === 0)).toBe(true); // the retry recovered every individual
        expect(fingerprint(result)).toEqual(reference);
        expect(pool.liveWorkers).toBe(2);
      } finally {
        await pool.close();
      }
    });
  }

  it('an individual whose batch keeps failing comes back failed, ranked last, and the others are evaluated', async () => {
    // The first batch throws, and no retry is allowed.
    process.env.EVOGAIT_FAULT = 'throw';
    process.env.EVOGAIT_FAULT_MARKER = join(dir, 'no-retry');
    const pool = new NodeWorkerPool({ workers: 1, script, retries: 0 });
    try {
      const individuals = reference.population.slice(0, 4).map((g, id) => ({ id, genome: new Float32Array(g) }));
      const results = await pool.evaluate(settings, individuals);
      expect(results.map((r) => r.id)).toEqual([0, 1, 2, 3]);
      const failedOnes = results.filter((r) => r.failed);
      expect(failedOnes.length).toBeGreaterThan(0);
      expect(failedOnes.length).toBeLessThan(4);
      for (const r of failedOnes) {
        expect(r.fitness).toBeNaN();
        expect(r.failed).toBe('evaluation failed 1 times: injected fault');
      }
      for (const r of results.filter((x) => !x.failed)) expect(Number.isFinite(r.fitness)).toBe(true);
    } finally {
      await pool.close();
    }
  });

  it('a worker script that cannot start fails every individual at once, saying why, rather than hanging', async () => {
    const pool = new NodeWorkerPool({ workers: 1, script: join(dir, 'missing-worker.mjs') });
    try {
      const individuals = reference.population.slice(0, 4).map((g, id) => ({ id, genome: new Float32Array(g) }));
      const results = await pool.evaluate(settings, individuals); // hung before: workerpool left the other batches queued
      expect(results.map((r) => r.id)).toEqual([0, 1, 2, 3]);
      for (const r of results) expect(r.failed).toMatch(/^the worker threads cannot start: .*Cannot find module/);
    } finally {
      await pool.close();
    }
  });

  it('a generation whose every evaluation failed stops the run, saying why, rather than going on blind', async () => {
    const failing = failingEvaluator('public/models/monoped.xml has changed');
    const run = await evolve({ ...settings, evolution: { ...settings.evolution, maxGenerations: 50 } }, getCharacter('monoped'), failing);
    expect(failing.batches).toBe(1);
    expect(run.history).toHaveLength(1); // generation 0 only
    expect(run.stopReasons).toEqual([{ reason: 'allFailed', message: 'every evaluation of generation 0 failed: public/models/monoped.xml has changed' }]);
  });
});
