/**
 * A worker thread set up as an evaluation worker is (one MuJoCo module, one Sim, one
 * EpisodeRunner), running episodes and reporting what its memory came to: the WebAssembly
 * heap (heapBytes) and the peak of its own V8 heap.
 */
import { parentPort, workerData } from 'node:worker_threads';
import { createCharacterSim } from '../src/characters/model-xml-node.ts';
import { getCharacter } from '../src/characters/registry.ts';
import type { Settings } from '../src/core/settings.ts';
import { EpisodeRunner } from '../src/sim/episode.ts';
import { heapBytes, loadMujoco } from '../wasm/mujoco.ts';

export interface MemoryRequest {
  character: string;
  settings: Settings;
  genomes: number[][];
}

export interface MemoryReport {
  wasmHeapBytes: number;
  v8HeapPeakBytes: number;
  /** V8's external memory (the WebAssembly heap is counted here too). */
  externalBytes: number;
  /** Rise of the peak RSS of a fresh process over its RSS before the worker started (set by mem-child.ts). */
  rssBytes?: number;
  /** Further rise with a second worker running beside the first (set by measureMemory). */
  rssSecondWorkerBytes?: number;
}

const request = workerData as MemoryRequest;
const mj = await loadMujoco();
const sim = createCharacterSim(mj, getCharacter(request.character));
const runner = new EpisodeRunner(sim, getCharacter(request.character), request.settings);
let v8Peak = process.memoryUsage().heapUsed;
for (const genome of request.genomes) {
  runner.run(Float32Array.from(genome));
  v8Peak = Math.max(v8Peak, process.memoryUsage().heapUsed);
}
const report: MemoryReport = { wasmHeapBytes: heapBytes(sim.data), v8HeapPeakBytes: v8Peak, externalBytes: process.memoryUsage().external };
sim.dispose();
parentPort!.postMessage(report);
