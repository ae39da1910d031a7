/**
 * Evaluation on Node worker threads, through workerpool (a task queue, so faster workers take
 * more batches; a crashed or timed-out worker is replaced). A batch that fails is retried; an
 * individual whose batch keeps failing comes back failed (NaN fitness, ranked last), and the
 * run goes on.
 */
import os from 'node:os';
import { fileURLToPath } from 'node:url';
import workerpool from 'workerpool';
import type { Settings } from '../core/settings.ts';
import { NominalCache } from './nominal-cache.ts';
import { guidedBatches, packBatch, type BatchResult } from './protocol.ts';
import { collect, failed } from './results.ts';
import type { Conditions, Evaluation, Evaluator, Individual } from './types.ts';

export interface NodePoolOptions {
  /** Worker threads; default: the core count. */
  workers?: number;
  /** A batch running longer than this (ms) is abandoned and its worker replaced. 0 = none. */
  deadlineMs?: number;
  /** Attempts per batch beyond the first. */
  retries?: number;
  /** The worker's entry file; tests substitute one that fails on purpose. */
  script?: string;
}

export class NodeWorkerPool implements Evaluator {
  readonly workers: number;
  private readonly pool: workerpool.Pool;
  private readonly options: Required<NodePoolOptions>;
  private closed = false;
  private readonly nominals = new NominalCache();
  private started: Promise<string> | undefined;
  /**
   * Seconds the workers have spent evaluating, summed over them (the batches that came back):
   * against workers × wall time, what the pool's scheduling and messages leave idle.
   */
  busySeconds = 0;

  constructor(options: NodePoolOptions = {}) {
    this.workers = Math.max(1, options.workers ?? os.availableParallelism());
    const script = options.script ?? fileURLToPath(new URL('./node-worker-entry.mjs', import.meta.url));
    this.options = { workers: this.workers, deadlineMs: 0, retries: 2, ...options, script };
    this.pool = workerpool.pool(script, {
      maxWorkers: this.workers,
      minWorkers: this.workers,
      workerType: 'thread',
    });
  }

  async evaluate(settings: Settings, individuals: readonly Individual[], conditions: Conditions = {}): Promise<Evaluation[]> {
    if (this.closed) throw new Error('the worker pool was closed');
    return this.nominals.evaluate(settings, individuals, conditions, (hinted) => this.evaluateInBatches(settings, hinted, conditions));
  }

  private async evaluateInBatches(settings: Settings, individuals: readonly Individual[], conditions: Conditions): Promise<Evaluation[]> {
    const cannotStart = await this.startProblem();
    if (cannotStart) return individuals.map((ind) => failed(ind.id, cannotStart));
    // Shrinking batches: in 32 equal ones per worker (1–2 individuals each), 2 workers sat idle
    // for 4 % of a monoped generation, mostly between batches; in these, 2.4 % (session 42).
    const batches = guidedBatches(individuals, this.workers);
    const failures = new Map<number, string>();
    const results = await Promise.all(
      batches.map(async (batch) => {
        const outcome = await this.runWithRetries(settings, batch, conditions);
        if ('error' in outcome) for (const ind of batch) failures.set(ind.id, outcome.error);
        return 'error' in outcome ? undefined : outcome;
      }),
    );
    const ok = results.filter((r): r is BatchResult => r !== undefined);
    for (const r of ok) this.busySeconds += r.seconds;
    return collect(individuals, ok, failures);
  }

  /**
   * Why the worker threads cannot start ('' once one has answered). Asked once, before the first
   * batch: where a worker's script fails to load, workerpool rejects the task it was given and
   * leaves every other queued task waiting for ever, so a generation of batches would hang.
   * `methods` is workerpool's own, which every worker answers.
   */
  private startProblem(): Promise<string> {
    this.started ??= this.pool.exec('methods', []).then(
      () => '',
      (err: unknown) => `the worker threads cannot start: ${err instanceof Error ? err.message : String(err)}`,
    );
    return this.started;
  }

  /** Memory of one worker (whichever is free first), after a full garbage collection. */
  async memory(): Promise<{ wasmHeapBytes: number; jsHeapUsed: number; handles: { created: number; deleted: number; live: number } }> {
    return this.pool.exec('memory', []);
  }

  /** Live worker threads (a crashed one is replaced before the next batch). */
  get liveWorkers(): number {
    return this.pool.stats().totalWorkers;
  }

  async close(): Promise<void> {
    if (this.closed) return;
    this.closed = true;
    await this.pool.terminate();
  }

  private async runWithRetries(settings: Settings, batch: readonly Individual[], conditions: Conditions): Promise<BatchResult | { error: string }> {
    let lastError = '';
    for (let attempt = 0; attempt <= this.options.retries; attempt++) {
      const request = packBatch(settings, batch, conditions);
      try {
        let task = this.pool.exec('evaluate', [request], { transfer: [request.genes.buffer, request.ids.buffer] });
        if (this.options.deadlineMs > 0) task = task.timeout(this.options.deadlineMs);
        return (await task) as BatchResult;
      } catch (err) {
        lastError = err instanceof Error ? err.message : String(err);
      }
    }
    return { error: `evaluation failed ${this.options.retries + 1} times: ${lastError}` };
  }
}
