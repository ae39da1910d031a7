/**
 * Evaluation in browser Web Workers, through workerpool in its browser mode: module workers
 * (`type: 'module'`), one single-threaded MuJoCo each, no SharedArrayBuffer, so no
 * cross-origin-isolation headers. Same structure as the Node pool: batches go through a task
 * queue (faster workers take more), a failed batch is retried, a crashed or timed-out worker is
 * replaced, and an individual whose batch keeps failing comes back failed (NaN fitness).
 */
import workerpool from 'workerpool';
import workerUrl from './web-worker.ts?worker&url';
import type { Settings } from '../core/settings.ts';
import type { LoadFailureEvent } from './web-worker.ts';
import { NominalCache } from './nominal-cache.ts';
import { packBatch, splitBatches, type BatchResult } from './protocol.ts';
import { collect } from './results.ts';
import type { Conditions, Evaluation, Evaluator, Individual } from './types.ts';

export interface WebPoolOptions {
  /** Where the workers fetch the MJCF files: the page's `models/` folder as an absolute URL. */
  modelsBase: string;
  /** Web Workers; default: hardware concurrency − 1 (the page keeps a core), at least 1. */
  workers?: number;
  /** Batches per worker per call, at most: more balance load, fewer cut message overhead. */
  batchesPerWorker?: number;
  /**
   * Fewest individuals per batch while every worker still gets one. A worker takes its next
   * batch only when the page has handled the previous result, which a busy page (a slow
   * software-rendered frame) delays: small populations go in a few large batches.
   */
  minBatchSize?: number;
  /** A batch running longer than this (ms) is abandoned and its worker replaced. 0 = none. */
  deadlineMs?: number;
  /** Attempts per batch beyond the first. */
  retries?: number;
  /** Called as batches finish, with the individuals done and in all, for a progress bar. */
  onProgress?: (done: number, total: number) => void;
}

/** Workers to use by default on this machine. */
export function defaultWorkerCount(): number {
  return Math.max(1, (globalThis.navigator?.hardwareConcurrency ?? 2) - 1);
}

export class WebWorkerPool implements Evaluator {
  readonly workers: number;
  private readonly pool: workerpool.Pool;
  private readonly options: Required<WebPoolOptions>;
  private closed = false;
  private readonly nominals = new NominalCache();

  constructor(options: WebPoolOptions) {
    this.workers = Math.max(1, Math.floor(options.workers ?? defaultWorkerCount()));
    this.options = { batchesPerWorker: 4, minBatchSize: 8, deadlineMs: 120_000, retries: 2, onProgress: () => {}, ...options, workers: this.workers };
    this.pool = workerpool.pool(workerUrl, {
      maxWorkers: this.workers,
      minWorkers: this.workers, // started now, so MuJoCo loads before the first generation
      workerType: 'web',
      workerOpts: { type: 'module' },
    });
  }

  async evaluate(settings: Settings, individuals: readonly Individual[], conditions: Conditions = {}): Promise<Evaluation[]> {
    if (this.closed) throw new Error('the worker pool was closed');
    return this.nominals.evaluate(settings, individuals, conditions, (hinted) => this.evaluateInBatches(settings, hinted, conditions));
  }

  private async evaluateInBatches(settings: Settings, individuals: readonly Individual[], conditions: Conditions): Promise<Evaluation[]> {
    const { batchesPerWorker, minBatchSize } = this.options;
    const count = Math.max(this.workers, Math.min(this.workers * batchesPerWorker, Math.ceil(individuals.length / minBatchSize)));
    const batches = splitBatches(individuals, count);
    const failures = new Map<number, string>();
    let done = 0;
    this.options.onProgress(0, individuals.length);
    const results = await Promise.all(
      batches.map(async (batch) => {
        const outcome = await this.runWithRetries(settings, batch, conditions);
        if ('error' in outcome) for (const ind of batch) failures.set(ind.id, outcome.error);
        done += batch.length;
        if (!this.closed) this.options.onProgress(done, individuals.length);
        return 'error' in outcome ? undefined : outcome;
      }),
    );
    const ok = results.filter((r): r is BatchResult => r !== undefined);
    return collect(individuals, ok, failures);
  }

  /** Live workers (a crashed one is replaced before the next batch). */
  get liveWorkers(): number {
    return this.pool.stats().totalWorkers;
  }

  /** Terminates the workers at once; batches in flight fail. A second call does nothing. */
  async close(): Promise<void> {
    if (this.closed) return;
    this.closed = true;
    await this.pool.terminate(true);
  }

  private async runWithRetries(settings: Settings, batch: readonly Individual[], conditions: Conditions): Promise<BatchResult | { error: string }> {
    let lastError = '';
    for (let attempt = 0; attempt <= this.options.retries && !this.closed; attempt++) {
      const request = packBatch(settings, batch, conditions);
      let loadFailure = '';
      const on = (event: Partial<LoadFailureEvent>) => (loadFailure = event.loadFailure ?? loadFailure);
      try {
        let task = this.pool.exec('evaluate', [request, this.options.modelsBase], { transfer: [request.genes.buffer, request.ids.buffer], on });
        if (this.options.deadlineMs > 0) task = task.timeout(this.options.deadlineMs);
        return (await task) as BatchResult;
      } catch (err) {
        lastError = loadFailure || cleanMessage(err);
      }
    }
    return { error: this.closed ? 'the worker pool was closed' : `evaluation failed ${this.options.retries + 1} times: ${lastError}` };
  }
}

/**
 * workerpool wraps a worker's uncaught error as "Workerpool Worker error: Uncaught Error: …"; keep
 * the words that say why. A browser gives the page no message for a worker's error event, so
 * workerpool says "Unknown worker error": errors inside a task come back as the task's error, and a
 * failed load of MuJoCo is announced first (web-worker.ts), so what is left is a worker whose
 * script did not start.
 */
function cleanMessage(err: unknown): string {
  const text = (err instanceof Error ? err.message : String(err)).replace(/^Workerpool Worker error:\s*/, '');
  if (text === 'Unknown worker error') return 'a worker stopped without a message: its script failed to load or to start (the browser console says more)';
  return text.replace(/^Uncaught (\w*Error: )?/, '');
}
