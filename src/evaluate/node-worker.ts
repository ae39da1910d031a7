/**
 * Entry of a Node worker thread: one MuJoCo module, one BatchRunner, one operation. As an
 * entry point it wires the characters (registry + files) into the evaluation layer.
 */
import workerpool from 'workerpool';
import { nodeCharacterSource } from '../characters/model-xml-node.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { BatchRunner } from './batch.ts';
import type { BatchRequest } from './protocol.ts';

const runner = loadMujoco().then((mj) => new BatchRunner(mj, nodeCharacterSource));

workerpool.worker({
  async evaluate(request: BatchRequest) {
    const result = await (await runner).run(request);
    return new workerpool.Transfer(result, [result.fitness.buffer, result.ids.buffer]);
  },
});
