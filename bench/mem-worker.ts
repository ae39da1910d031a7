/**
 * A worker thread set up as an evaluation worker is (one MuJoCo module, one Sim, one
 * EpisodeRunner), running episodes and reporting what its memory came to: the WebAssembly
 * heap (heapBytes), the peak of its own V8 heap, and what an episode allocates on that heap
 * once the code is optimised (an episode's step should allocate nothing).
 */
import v8 from 'node:v8';
import { parentPort, workerData } from 'node:worker_threads';
import { createCharacterSim } from '../src/characters/model-xml-node.ts';
import { getCharacter } from '../src/characters/registry.ts';
import type { Settings } from '../src/core/settings.ts';
import { EpisodeRunner } from '../src/sim/episode.ts';
import { heapBytes, loadMujoco } from '../wasm/mujoco.ts';
import { fullLengthSettings } from './measure.ts';
import { summarise } from './stats.ts';

export interface MemoryRequest {
  character: string;
  settings: Settings;
  genomes: number[][];
  /** Seconds of episodes before the allocation is measured, so that it is the optimised code's. */
  warmupSeconds: number;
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
  /** JavaScript heap allocated per physics step of a full-length episode (its per-episode allocations included), the median over the genomes. */
  allocatedBytesPerStep: number;
  /** JavaScript heap allocated per episode with the request's settings, the median over the genomes. */
  allocatedBytesPerEpisode: number;
}

/** Bytes in use in V8's young generation, where an episode's short-lived objects go. */
function youngBytes(): number {
  let bytes = 0;
  for (const s of v8.getHeapSpaceStatistics()) if (s.space_name === 'new_space' || s.space_name === 'new_large_object_space') bytes += s.space_used_size;
  return bytes;
}

/**
 * The median over the genomes of what `run` allocates (bytes) and of that ÷ the steps it
 * returns. A run during which a scavenge emptied the young generation (it shrank) is run again.
 */
function allocation(genomes: readonly Float32Array[], run: (genome: Float32Array) => number): { perRun: number; perStep: number } {
  const perRun: number[] = [];
  const perStep: number[] = [];
  for (const genome of genomes) {
    for (let attempt = 0; attempt < 3; attempt++) {
      const before = youngBytes();
      const steps = run(genome);
      const bytes = youngBytes() - before;
      if (bytes < 0) continue;
      perRun.push(bytes);
      perStep.push(bytes / Math.max(1, steps));
      break;
    }
  }
  return { perRun: summarise(perRun).median, perStep: summarise(perStep).median };
}

const request = workerData as MemoryRequest;
const mj = await loadMujoco();
const spec = getCharacter(request.character);
const sim = createCharacterSim(mj, spec);
const runner = new EpisodeRunner(sim, spec, request.settings);
const genomes = request.genomes.map((g) => Float32Array.from(g));
let v8Peak = process.memoryUsage().heapUsed;
for (const genome of genomes) {
  runner.run(genome);
  v8Peak = Math.max(v8Peak, process.memoryUsage().heapUsed);
}
const full = new EpisodeRunner(sim, spec, fullLengthSettings(request.settings));
const runFull = (genome: Float32Array) => full.run(genome).terms.physicsSteps;
const runDefault = (genome: Float32Array) => runner.run(genome).terms.physicsSteps;
// Optimised code first: unoptimised code boxes every number it stores.
const warm = performance.now() + request.warmupSeconds * 1000;
for (let g = 0; performance.now() < warm; g++) {
  runFull(genomes[g % genomes.length]);
  runDefault(genomes[g % genomes.length]);
}
const report: MemoryReport = {
  wasmHeapBytes: heapBytes(sim.data),
  v8HeapPeakBytes: v8Peak,
  externalBytes: process.memoryUsage().external,
  allocatedBytesPerStep: allocation(genomes, runFull).perStep,
  allocatedBytesPerEpisode: allocation(genomes, runDefault).perRun,
};
sim.dispose();
parentPort!.postMessage(report);
