/**
 * A fresh process that starts `workers` worker threads at once, each set up as an evaluation
 * worker (see mem-worker.ts), and reports what they cost: the largest WebAssembly and V8 heaps
 * among them, and the rise of this process's peak RSS over its RSS before they started. A
 * fresh process, because a process that has already freed memory reuses it without its RSS
 * rising.
 *
 * Reads a MemoryRequest (plus `workers`, default 1) as JSON on stdin; prints a MemoryReport
 * as JSON on stdout.
 */
import { readFileSync } from 'node:fs';
import { Worker } from 'node:worker_threads';
import type { MemoryReport, MemoryRequest } from './mem-worker.ts';

const request = JSON.parse(readFileSync(0, 'utf8')) as MemoryRequest & { workers?: number };
const rssBefore = process.memoryUsage.rss();
const workers = Array.from({ length: request.workers ?? 1 }, () => new Worker(new URL('./ts-worker-entry.mjs', import.meta.url), { workerData: { ...request, module: new URL('./mem-worker.ts', import.meta.url).href } }));
const reports = await Promise.all(
  workers.map(
    (worker) =>
      new Promise<MemoryReport>((resolve, reject) => {
        worker.once('message', resolve);
        worker.once('error', reject);
      }),
  ),
);
// maxRSS is in KiB: the peak over the process's life, reached while the workers ran.
const rssPeak = process.resourceUsage().maxRSS * 1024;
await Promise.all(workers.map((w) => w.terminate()));
const largest = (key: 'wasmHeapBytes' | 'v8HeapPeakBytes' | 'externalBytes' | 'allocatedBytesPerStep' | 'allocatedBytesPerEpisode') => Math.max(...reports.map((r) => r[key]));
const report: MemoryReport = {
  wasmHeapBytes: largest('wasmHeapBytes'),
  v8HeapPeakBytes: largest('v8HeapPeakBytes'),
  externalBytes: largest('externalBytes'),
  rssBytes: rssPeak - rssBefore,
  allocatedBytesPerStep: largest('allocatedBytesPerStep'),
  allocatedBytesPerEpisode: largest('allocatedBytesPerEpisode'),
};
process.stdout.write(JSON.stringify(report));
