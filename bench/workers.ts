/**
 * Worker scaling: the same evolution run (same seed, so the very same genomes every
 * generation) on NodeWorkerPools of 1, 2, … workers; seconds per generation (ask, evaluate,
 * tell) and evaluations per second. Each pool first runs `warmupEpisodes` full-length episodes
 * per worker (a fresh thread's WebAssembly runs 2–3× slower until it has tiered up), then
 * generation 0, untimed.
 */
import type { CharacterSpec } from '../src/core/character.ts';
import { cloneSettings, DEFAULT_SETTINGS, type Settings } from '../src/core/settings.ts';
import { centerCrossingGenome } from '../src/core/init.ts';
import { createRng } from '../src/core/random.ts';
import { EvolutionRun } from '../src/evaluate/evolution.ts';
import { characterShape } from '../src/sim/sensors.ts';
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
  const shape = characterShape(spec, settings.controller.neurons, settings.controller.reflexes);
  const rng = createRng(settings.seed).fork('bench-warmup');
  const warmGenomes = Array.from({ length: 8 }, () => centerCrossingGenome(shape, rng, { targetPeriod: settings.controller.cpgPeriod }));
  const warmSettings = cloneSettings(settings);
  warmSettings.episode.fallGrace = warmSettings.episode.seconds;
  const rows: WorkerRow[] = [];
  for (const workers of workerCounts) {
    onProgress?.(`${spec.id}: ${workers} worker${workers > 1 ? 's' : ''}: warm-up, generation 0, then ${generations} timed`);
    const pool = new NodeWorkerPool({ workers });
    const times: number[] = [];
    let steps = 0;
    let evaluations = 0;
    let population = 0;
    let memory: { wasmHeapBytes: number; jsHeapUsed: number }[] = [];
    try {
      await pool.evaluate(warmSettings, Array.from({ length: warmupEpisodes * workers }, (_, id) => ({ id, genome: warmGenomes[id % warmGenomes.length] })));
      const run = await EvolutionRun.start(settings, spec, pool);
      population = run.config.populationSize;
      for (let g = 0; g < generations; g++) {
        const before = { ...run.stats };
        const t = performance.now();
        await run.next();
        times.push((performance.now() - t) / 1000);
        steps += run.stats.physicsSteps - before.physicsSteps;
        evaluations += run.stats.evaluations - before.evaluations;
      }
      // As many requests as workers, sent together: each idle worker takes one.
      memory = await Promise.all(Array.from({ length: workers }, () => pool.memory()));
    } finally {
      await pool.close();
    }
    const perGen = summarise(times);
    const evaluationsPerSecond = evaluations / times.reduce((a, b) => a + b, 0);
    const speedup = rows.length ? summarise(times.map((t, g) => rows[0].generationSeconds[g] / t)).median : 1;
    rows.push({
      workers,
      population,
      seconds: settings.episode.seconds,
      generations,
      secondsPerGeneration: perGen,
      generationSeconds: times,
      evaluationsPerSecond,
      evaluationsPerGeneration: evaluations / generations,
      stepsPerGeneration: steps / generations,
      speedup,
      efficiency: speedup / (workers / (rows[0]?.workers ?? workers)),
      workerWasmHeapBytes: Math.max(...memory.map((m) => m.wasmHeapBytes)),
      workerJsHeapUsedBytes: Math.max(...memory.map((m) => m.jsHeapUsed)),
    });
  }
  return rows;
}
