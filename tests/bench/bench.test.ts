/**
 * A smoke run of `npm run bench` in --quick mode: it runs, every table prints every column for
 * every character, and bench's results file has every field. No timing is asserted: the figures
 * of a smoke run mean nothing, and a test must not depend on the machine's speed.
 *
 * The native part runs only where a venv with mujoco already exists (--no-install): a test
 * does not pip-install. Either way its columns print, with figures or with the reason.
 */
import { spawnSync, type SpawnSyncReturns } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { table } from './table-text.ts';

const root = new URL('../..', import.meta.url).pathname;
const out = join(mkdtempSync(join(tmpdir(), 'evogait-bench-')), 'results.json');
const characters = ['monoped', 'biped'];

let run: SpawnSyncReturns<string>;
beforeAll(() => {
  run = spawnSync(process.execPath, ['--import', 'tsx', 'bench/run.ts', '--quick', '--no-install', '--characters', characters.join(','), '--out', out], {
    cwd: root,
    encoding: 'utf8',
    timeout: 180_000,
  });
}, 200_000);

function expectRows(rows: string[][], width: number, perCharacter = 1) {
  expect(rows.map((r) => r[0])).toEqual(characters.flatMap((c) => Array(perCharacter).fill(c)));
  for (const r of rows) {
    expect(r, r.join(' | ')).toHaveLength(width);
    for (const cell of r) expect(cell).not.toBe('');
  }
}

describe('npm run bench --quick', () => {
  it('runs to the end', () => {
    expect(run.status, run.stderr).toBe(0);
    expect(run.stdout).toMatch(/^machine: .+, \d+ logical CPUs/m);
    expect(run.stdout).toMatch(/node v\d+.*@mujoco\/mujoco \d+\.\d+\.\d+/);
  });

  it('prints every column of every table', () => {
    const s = run.stdout;
    const bare = table(s, ['character', 'WASM (Node)', 'native C (mujoco.rollout)', 'WASM/native', 'µs/step WASM', 'µs/step native', 'end |Δqpos|']);
    expectRows(bare, 7);
    const pairs = table(s, ['character', 'broad phase (earlier model)', 'explicit pairs (model now)', 'pairs ÷ broad phase', 'same end state']);
    expectRows(pairs, 5);
    for (const r of pairs) expect(r[4]).toBe('yes, bit for bit');
    const episodes = table(s, ['character', 'episodes/s (default)', 'steps/s (default)', 'steps/ep', 'full-length steps/s', 'replay steps/s', 'full ÷ bare', 'overhead µs/step', 'of it, eligibility test', 'per core ÷ native']);
    expectRows(episodes, 10);
    for (const r of episodes) expect(r[6]).toMatch(/[✓✗] \(≥ 0\.95\) \[.+–.+\]$/);
    const workers = table(s, ['character', 'workers', 'μ', 's/generation', 'evals/s', 'steps/eval', 'speedup', 'efficiency', 'busy', 'worker speed', 'machine ceiling', 'speedup ÷ ceiling', 'worker WASM / JS heap', 'target']);
    const counts = new Set(workers.map((r) => r[1]));
    expectRows(workers, 14, counts.size);
    for (const r of workers) expect(r[8]).toMatch(/^\d+\.\d %$/);
    const memory = table(s, ['character', 'WASM heap', 'V8 heap (peak)', 'V8 external', 'RSS, 1st worker', 'RSS, 2nd worker', 'allocated, full-length', 'allocated, default episode']);
    expectRows(memory, 8);
    for (const r of memory) {
      for (const cell of r.slice(1, 6)) expect(cell).toMatch(/MiB$/);
      expect(r[6]).toMatch(/^[\d.]+k? B\/step$/);
      expect(r[7]).toMatch(/^[\d.]+k? kB$/);
    }
    // Native: figures, or the reason it was skipped.
    expect(s).toMatch(/native: Python mujoco \d|native comparison skipped: /);
  });

  it('writes every field to the results file', () => {
    const doc = JSON.parse(readFileSync(out, 'utf8'));
    expect(doc.format).toBe('evogait-bench');
    const node = doc.node;
    expect(Object.keys(node).sort()).toEqual(['characters', 'config', 'machine', 'native', 'targets', 'timestamp', 'wallSeconds']);
    expect(node.config.quick).toBe(true);
    for (const key of ['cpu', 'cpus', 'availableParallelism', 'node', 'v8', 'mujocoWasm', 'platform', 'totalMemoryBytes', 'loadAverageStart', 'loadAverageEnd']) expect(node.machine).toHaveProperty(key);
    expect(typeof node.native.ok).toBe('boolean');
    expect(Object.keys(node.characters)).toEqual(characters);
    const rate = (s: { median: number; min: number; max: number; n: number }) => {
      expect(s.n).toBe(node.config.reps);
      for (const v of [s.median, s.min, s.max]) expect(v).toBeGreaterThan(0);
      expect(s.min).toBeLessThanOrEqual(s.median);
      expect(s.median).toBeLessThanOrEqual(s.max);
    };
    for (const id of characters) {
      const c = node.characters[id];
      rate(c.bare.stepsPerSecond);
      rate(c.episodes.episodesPerSecond);
      rate(c.episodes.stepsPerSecond);
      rate(c.full.stepsPerSecond);
      rate(c.replay.stepsPerSecond);
      expect(c.replay.bitExact).toBe(true);
      rate(c.pairs.broadPhase);
      rate(c.pairs.pairs);
      expect(c.pairs.speedup).toBeGreaterThan(0);
      expect(c.pairs.bitExact).toBe(true);
      for (const v of [c.overhead.usPerStepVsReplay, c.overhead.usPerStepVsBare, c.overhead.eligibilityUsPerStep, c.fullOverBare, c.bare.usPerStep, c.full.usPerStep, c.replay.usPerStep]) expect(Number.isFinite(v)).toBe(true);
      expect(c.full.meanSteps).toBeGreaterThan(0);
      expect(c.full.meanSteps).toBeLessThanOrEqual(Math.round(node.config.seconds / c.timestep));
      expect(c.wasmHeapBytes).toBeGreaterThan(0);
      for (const key of ['wasmHeapBytes', 'v8HeapPeakBytes', 'externalBytes', 'rssBytes']) expect(c.memory[key]).toBeGreaterThan(0);
      expect(Number.isFinite(c.memory.rssSecondWorkerBytes)).toBe(true);
      for (const key of ['allocatedBytesPerStep', 'allocatedBytesPerEpisode']) expect(c.memory[key]).toBeGreaterThanOrEqual(0);
      if (node.native.ok) {
        rate(c.native.bare);
        rate(c.native.episodes);
        for (const key of ['wasmOverNative', 'fullOverNative', 'finalQposMaxDiff']) expect(Number.isFinite(c.native[key])).toBe(true);
      } else {
        expect(c.native).toBeNull();
        expect(node.native.reason).toMatch(/\S/);
      }
      expect(c.workers.map((w: { workers: number }) => w.workers)).toEqual(node.config.workers);
      for (const w of c.workers) {
        for (const key of ['population', 'seconds', 'generations', 'evaluationsPerSecond', 'stepsPerGeneration', 'speedup', 'efficiency', 'utilisation', 'workerStepsPerSecond', 'workerSpeed', 'workerWasmHeapBytes', 'workerJsHeapUsedBytes']) expect(w[key]).toBeGreaterThan(0);
        // The workers' busy time lies within the generations' wall time.
        expect(w.utilisation).toBeLessThanOrEqual(1);
        expect(w.secondsPerGeneration.n).toBe(node.config.generations);
      }
      expect(c.ceiling.map((r: { threads: number }) => r.threads)).toEqual(node.config.workers);
      for (const r of c.ceiling) for (const key of ['stepsPerSecond', 'speedup']) expect(r[key]).toBeGreaterThan(0);
    }
    const measures = new Set(node.targets.map((t: { measure: string }) => t.measure));
    expect(measures.has('full-episode throughput ÷ bare stepping')).toBe(true);
    expect(measures.has('full episodes per core ÷ native C bare stepping (Node)')).toBe(true);
    for (const t of node.targets) expect(['≥', '≤']).toContain(t.op);
  });
});
