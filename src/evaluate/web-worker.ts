/**
 * Entry of a browser Web Worker (a module worker started by `WebWorkerPool`): one
 * single-threaded MuJoCo, one BatchRunner, one operation. MuJoCo starts loading as soon as
 * the worker starts, so the first batch does not wait for it.
 *
 * A worker whose MuJoCo fails to load is of no use: it tells the pool why (an event: the
 * browser does not pass an uncaught error's message to the page), then raises an uncaught
 * error, which workerpool takes as a crashed worker, so the batch is retried on a fresh one.
 */
import workerpool from 'workerpool';
import { browserCharacterSource } from '../characters/model-xml-browser.ts';
import { loadMujocoInBrowser } from '../../wasm/browser.ts';
import type { Mujoco } from '../../wasm/mujoco.ts';
import { BatchRunner } from './batch.ts';
import type { BatchRequest } from './protocol.ts';

/** Starts the message of a worker that dies because MuJoCo did not load. */
const LOAD_FAILURE = 'A worker could not load MuJoCo';

/** What a worker emits before it dies of a failed load (see WebWorkerPool). */
export interface LoadFailureEvent {
  loadFailure: string;
}

const mujoco: Promise<Mujoco> = loadMujocoInBrowser();
mujoco.catch(() => {}); // reported when a batch needs it, not as an unhandled rejection
let runner: { modelsBase: string; runner: BatchRunner } | undefined;

async function runnerFor(modelsBase: string): Promise<BatchRunner> {
  let mj: Mujoco;
  try {
    mj = await mujoco;
  } catch (err) {
    const message = `${LOAD_FAILURE}: ${err instanceof Error ? err.message : String(err)}`;
    workerpool.workerEmit({ loadFailure: message } satisfies LoadFailureEvent);
    setTimeout(() => {
      throw new Error(message);
    });
    return new Promise<never>(() => {}); // the crash ends this task
  }
  if (runner?.modelsBase !== modelsBase) {
    runner?.runner.dispose();
    runner = { modelsBase, runner: new BatchRunner(mj, browserCharacterSource(modelsBase)) };
  }
  return runner.runner;
}

workerpool.worker({
  async evaluate(request: BatchRequest, modelsBase: string) {
    const result = await (await runnerFor(modelsBase)).run(request);
    return new workerpool.Transfer(result, [result.fitness.buffer, result.steps.buffer, result.ids.buffer]);
  },
});
