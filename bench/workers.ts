/**
 * Worker scaling: the same evolution run (same seed, so the very same genomes every
 * generation) on NodeWorkerPools of 1, 2, … workers, their generations timed in turn (the
 * order alternating generation by generation); seconds per generation (ask, evaluate, tell)
 * and evaluations per second. Each pool first runs
 * `warmupEpisodes` full-length episodes per worker (a fresh thread's WebAssembly runs 2–3×
 * slower until it has tiered up), then generation 0, untimed.
 */
import type { CharacterSpec } from '../src/core/character.ts';
import { cloneSettings, DEFAULT_SETTINGS, type Settings } from '../src/core/settings.ts';
import { centerCrossingGenome } from '../src/core/init.ts';
import { createRng } from '../src/core/random.ts';
import { EvolutionRun } from '../src/evaluate/evolution.ts';
import { controllerShape } from '../src/sim/sensors.ts';
import { NodeWorkerPool } from '../src/evaluate/node-pool.ts';
import { summarise, type Summary } from './stats.ts';

export interface WorkerRow {
  workers: number;
  population: number;
  seconds: number;
  /** Generations timed (after generation 0). */
  generations: number;
  secondsPerGeneration: Summary;
  /** Each timed generation's seconds, in order: the same generations (the same genomes) for every worker count. */
  generationSeconds: number[];
  /** Evaluations of the timed generations (λ children each) ÷ their seconds. */
  evaluationsPerSecond: number;
  /** Evaluations per timed generation, on average. */
  evaluationsPerGeneration: number;
  /** Physics steps per timed generation, on average (the same for every worker count). */
  stepsPerGeneration: number;
  /**
   * The first row's seconds ÷ this row's, generation by generation (the very same work), median:
   * the generations differ severalfold in work (episodes end at falls), so medians of each
   * row's own seconds would pair different generations.
   */
  speedup: number;
  /** speedup ÷ workers. */
  efficiency: number;
  /**
   * The workers' busy seconds (evaluating batches, by their own clocks) ÷ (workers × the
   * generations' seconds): the share of the pool's capacity that evaluated. The rest is the
   * pool's: messages, waiting for the last batch, the main thread's ask and tell.
   */
  utilisation: number;
  /** Physics steps per busy second of one worker: how fast a worker steps while it works. */
  workerStepsPerSecond: number;
  /** Each timed generation's busy seconds, summed over the workers, in order. */
  busySeconds: number[];
  /**
   * A worker's steps per busy second ÷ the first row's, generation by generation (the same
   * work: the first row's busy seconds ÷ these), median, like the speedup: below 1 when the
   * workers slow each other down (shared caches, memory bandwidth, the turbo budget). In each
   * generation, speedup = workers × this × utilisation ÷ the first row's utilisation, so the
   * two split a shortfall between the cores and the pool.
   */
  workerSpeed: number;
  /** After the run, asked of every worker (after a full GC there): the largest WASM heap and JS heap, bytes. */
  workerWasmHeapBytes: number;
  workerJsHeapUsedBytes: number;
}

export function generationSettings(spec: CharacterSpec, seconds: number, population: number): Settings {
  const s = cloneSettings(DEFAULT_SETTINGS);
  s.character = spec.id;
  s.episode.seconds = seconds;
  s.evolution.populationSize = population;
  return s;
}

export async function measureWorkers(
  spec: CharacterSpec,
  settings: Settings,
  workerCounts: readonly number[],
  generations: number,
  warmupEpisodes: number,
  onProgress?: (line: string) => void,
): Promise<WorkerRow[]> {
  const shape = controllerShape(spec, settings.controller);
  const rng = createRng(settings.seed).fork('bench-warmup');
  const warmGenomes = Array.from({ length: 8 }, () => centerCrossingGenome(shape, rng, { targetPeriod: settings.controller.cpgPeriod }));
  const warmSettings = cloneSettings(settings);
  warmSettings.episode.fallGrace = warmSettings.episode.seconds;
  // One pool and one run per worker count, all alive at once, stepped generation by generation
  // in turn: the same seed makes every run the very same work, and each generation is timed on
  // every pool within seconds of the others, so a burst of load from a neighbour falls on all
  // of them rather than on one worker count's whole series. (An idle pool costs no CPU.) The
  // order alternates, forward then backward: in a fixed order two identical 2-worker lanes
  // differed by 10 % (session 16), the position in the turn biasing each lane's times.
  const lanes: { workers: number; pool: NodeWorkerPool; run?: EvolutionRun; times: number[]; steps: number; evaluations: number; busy: number[] }[] = [];
  const rows: WorkerRow[] = [];
  try {
    for (const workers of workerCounts) {
      onProgress?.(`${spec.id}: ${workers} worker${workers > 1 ? 's' : ''}: warm-up and generation 0`);
      const pool = new NodeWorkerPool({ workers });
      const lane: (typeof lanes)[number] = { workers, pool, times: [], steps: 0, evaluations: 0, busy: [] };
      lanes.push(lane);
      await pool.evaluate(warmSettings, Array.from({ length: warmupEpisodes * workers }, (_, id) => ({ id, genome: warmGenomes[id % warmGenomes.length] })));
      lane.run = await EvolutionRun.start(settings, spec, pool);
    }
    onProgress?.(`${spec.id}: ${generations} generations timed on ${workerCounts.join(', ')} workers in turn`);
    for (let g = 0; g < generations; g++) {
      for (const lane of g % 2 ? [...lanes].reverse() : lanes) {
        const run = lane.run!;
        const before = { ...run.stats };
        const busy = lane.pool.busySeconds;
        const t = performance.now();
        await run.next();
        lane.times.push((performance.now() - t) / 1000);
        lane.busy.push(lane.pool.busySeconds - busy);
        lane.steps += run.stats.physicsSteps - before.physicsSteps;
        lane.evaluations += run.stats.evaluations - before.evaluations;
      }
    }
    for (const lane of lanes) {
      const { workers, times, steps, evaluations, busy } = lane;
      const total = sum(times);
      // As many requests as workers, sent together: each idle worker takes one.
      const memory = await Promise.all(Array.from({ length: workers }, () => lane.pool.memory()));
      const speedup = rows.length ? summarise(times.map((t, g) => rows[0].generationSeconds[g] / t)).median : 1;
      rows.push({
        workers,
        population: lane.run!.config.populationSize,
        seconds: settings.episode.seconds,
        generations,
        secondsPerGeneration: summarise(times),
        generationSeconds: times,
        evaluationsPerSecond: evaluations / total,
        evaluationsPerGeneration: evaluations / generations,
        stepsPerGeneration: steps / generations,
        speedup,
        efficiency: speedup / (workers / (rows[0]?.workers ?? workers)),
        utilisation: sum(busy) / (workers * total),
        workerStepsPerSecond: steps / sum(busy),
        busySeconds: busy,
        workerSpeed: rows.length ? summarise(busy.map((b, g) => rows[0].busySeconds[g] / b)).median : 1,
        workerWasmHeapBytes: Math.max(...memory.map((m) => m.wasmHeapBytes)),
        workerJsHeapUsedBytes: Math.max(...memory.map((m) => m.jsHeapUsed)),
      });
    }
  } finally {
    await Promise.all(lanes.map((lane) => lane.pool.close()));
  }
  return rows;
}

function sum(xs: readonly number[]): number {
  return xs.reduce((a, b) => a + b, 0);
}
