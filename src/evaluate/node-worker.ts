/**
 * Entry of a Node worker thread: one MuJoCo module, one BatchRunner, one operation. As an
 * entry point it wires the characters (registry + files) into the evaluation layer.
 */
import workerpool from 'workerpool';
import { nodeCharacterSource } from '../characters/model-xml-node.ts';
import { setFlagsFromString } from 'node:v8';
import { runInNewContext } from 'node:vm';
import { handleCounts, loadMujoco } from '../../wasm/mujoco.ts';
import { BatchRunner } from './batch.ts';
import type { BatchRequest } from './protocol.ts';

const runner = loadMujoco().then((mj) => new BatchRunner(mj, nodeCharacterSource));

/** A full garbage collection in this thread, so heap samples compare like with like. */
function collectGarbage(): void {
  setFlagsFromString('--expose-gc');
  (runInNewContext('gc') as () => void)();
}

workerpool.worker({
  /** This worker's memory, after a full collection: for leak checks and the bench. */
  async memory() {
    await runner;
    collectGarbage();
    return { wasmHeapBytes: (await runner).heapBytes(), jsHeapUsed: process.memoryUsage().heapUsed, handles: handleCounts() };
  },
  async evaluate(request: BatchRequest) {
    const result = await (await runner).run(request);
    return new workerpool.Transfer(result, [result.fitness.buffer, result.steps.buffer, result.ids.buffer]);
  },
});
