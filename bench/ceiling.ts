/**
 * The machine's own parallel ceiling: k threads each stepping the same model bare (MuJoCo
 * alone, no controller, no pool, no messages), started together, against one. Cores that
 * share caches, memory bandwidth or a turbo budget — or a virtual machine's neighbours — make
 * it less than k; the worker scaling of the generations cannot beat it, so the scaling table
 * prints the two side by side.
 */
import { Worker } from 'node:worker_threads';
import type { Workload } from './measure.ts';
import type { CeilingReport, CeilingRequest } from './ceiling-worker.ts';

export interface CeilingRow {
  threads: number;
  /** Σ over the threads of steps/s. */
  stepsPerSecond: number;
  /** stepsPerSecond ÷ that of one thread. */
  speedup: number;
}

async function stepTogether(request: CeilingRequest, threads: number): Promise<number> {
  const workerData = { ...request, module: new URL('./ceiling-worker.ts', import.meta.url).href };
  const workers = Array.from({ length: threads }, () => new Worker(new URL('./ts-worker-entry.mjs', import.meta.url), { workerData }));
  const next = (w: Worker) =>
    new Promise<unknown>((resolve, reject) => {
      w.once('message', resolve);
      w.once('error', reject);
    });
  try {
    await Promise.all(workers.map(next));
    const reports = workers.map(next) as Promise<CeilingReport>[];
    for (const w of workers) w.postMessage('go');
    return (await Promise.all(reports)).reduce((sum, r) => sum + r.steps / r.seconds, 0);
  } finally {
    await Promise.all(workers.map((w) => w.terminate()));
  }
}

export async function measureCeiling(w: Workload, threadCounts: readonly number[], opts: { warmupSeconds: number; seconds: number }): Promise<CeilingRow[]> {
  const request: CeilingRequest = { character: w.character, ctrl: w.ctrl, steps: w.steps, nu: w.nu, ...opts };
  const rows: CeilingRow[] = [];
  for (const threads of threadCounts) {
    const stepsPerSecond = await stepTogether(request, threads);
    rows.push({ threads, stepsPerSecond, speedup: rows.length ? stepsPerSecond / rows[0].stepsPerSecond : 1 });
  }
  return rows;
}
