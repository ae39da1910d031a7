/**
 * One thread of the machine-ceiling measurement (ceiling.ts): bare stepping of the fixed
 * control sequence, nothing of evogait's own, for a set time once the parent says go.
 */
import { parentPort, workerData } from 'node:worker_threads';
import { createCharacterSim } from '../src/characters/model-xml-node.ts';
import { getCharacter } from '../src/characters/registry.ts';
import { loadMujoco } from '../wasm/mujoco.ts';
import { stepSequence } from './measure.ts';

export interface CeilingRequest {
  character: string;
  ctrl: number[];
  steps: number;
  nu: number;
  warmupSeconds: number;
  seconds: number;
}

export interface CeilingReport {
  steps: number;
  seconds: number;
}

const request = workerData as CeilingRequest;
const port = parentPort!;
const sim = createCharacterSim(await loadMujoco(), getCharacter(request.character));
const ctrl = Float64Array.from(request.ctrl);
const stepFor = (seconds: number): CeilingReport => {
  const start = performance.now();
  const end = start + seconds * 1000;
  let steps = 0;
  do steps += stepSequence(sim, ctrl, request.steps, request.nu);
  while (performance.now() < end);
  return { steps, seconds: (performance.now() - start) / 1000 };
};
stepFor(request.warmupSeconds);
port.postMessage('ready');
port.once('message', () => {
  port.postMessage(stepFor(request.seconds));
  sim.dispose();
});
