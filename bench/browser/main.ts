/**
 * The bench page: one Web Worker, created once, measures a character per call of
 * `window.evogaitBench(request)` (called by bench/browser/run.ts through Playwright).
 * Progress lines go to the console, where the driver prints them.
 */
import type { CharacterMeasure } from '../measure.ts';
import type { BrowserRequest, WorkerMessage } from './protocol.ts';

const worker = new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' });

function measure(request: Omit<BrowserRequest, 'base'>): Promise<{ measure: CharacterMeasure; userAgent: string }> {
  return new Promise((resolve, reject) => {
    worker.onmessage = (event: MessageEvent<WorkerMessage>) => {
      const m = event.data;
      if (m.kind === 'progress') console.log(m.line);
      else if (m.kind === 'result') resolve({ measure: m.measure, userAgent: m.userAgent });
      else reject(new Error(m.message));
    };
    worker.onerror = (event) => reject(new Error(`worker error: ${event.message}`));
    worker.postMessage({ ...request, base: document.baseURI } satisfies BrowserRequest);
  });
}

(globalThis as unknown as { evogaitBench: typeof measure }).evogaitBench = measure;
document.body.dataset.ready = 'true';
