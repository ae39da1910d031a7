/** The bench's command line and the sizes of its full and quick modes. */
import os from 'node:os';
import { characterIds, getCharacter } from '../src/characters/registry.ts';
import type { MeasureOptions } from './measure.ts';

export interface BenchConfig extends MeasureOptions {
  quick: boolean;
  characters: string[];
  /** Episode length (s) of every measurement. */
  seconds: number;
  /** Genomes per single-thread episode repetition. */
  genomes: number;
  /** Worker counts of the scaling measurement. */
  workers: number[];
  /** Generations timed per worker count (after generation 0). */
  generations: number;
  /** μ of the scaling measurement (0: each character's default). */
  population: number;
  /** Run the native comparison. */
  native: boolean;
  /** Create bench/.venv and pip-install mujoco when missing. */
  install: boolean;
  /** Run the worker-scaling part. */
  scaling: boolean;
  /** Where the results go. */
  out: string;
}

export const USAGE = `usage: tsx bench/run.ts [--quick] [--characters monoped,biped,quadruped] [--workers 1,2]
                        [--generations N] [--reps N] [--no-native] [--no-install] [--no-scaling]
                        [--out bench/results.json]
  --quick        a tiny smoke run: few repetitions, 0.5 s episodes, μ = 4
  --no-native    skip the native (Python mujoco) comparison
  --no-install   use bench/.venv only if it already has mujoco; never create it or pip-install
  --no-scaling   skip the worker-scaling part`;

export function parseArgs(argv: readonly string[], defaultOut: string): BenchConfig {
  const quick = argv.includes('--quick');
  const cores = os.availableParallelism();
  const upTo = (n: number) => Array.from({ length: n }, (_, i) => i + 1);
  const config: BenchConfig = quick
    ? { quick, characters: [...characterIds], seconds: 0.5, genomes: 2, reps: 2, bareRunsPerRep: 2, warmupSeconds: 0.05, workers: upTo(Math.min(2, cores)), generations: 1, population: 4, native: true, install: true, scaling: true, out: defaultOut }
    : { quick, characters: [...characterIds], seconds: 10, genomes: 12, reps: 7, bareRunsPerRep: 6, warmupSeconds: 1.5, workers: upTo(cores), generations: 8, population: 0, native: true, install: true, scaling: true, out: defaultOut };
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    const value = () => {
      const v = argv[++i];
      if (v === undefined || v.startsWith('--')) throw new Error(`${arg} needs a value\n${USAGE}`);
      return v;
    };
    const positiveInt = (v: string) => {
      const n = Number(v);
      if (!Number.isInteger(n) || n < 1) throw new Error(`${arg} must be a positive integer; got ${v}`);
      return n;
    };
    switch (arg) {
      case '--quick':
        break;
      case '--characters':
        config.characters = value().split(',').map((s) => getCharacter(s.trim()).id);
        break;
      case '--workers':
        config.workers = value().split(',').map(positiveInt);
        break;
      case '--generations':
        config.generations = positiveInt(value());
        break;
      case '--reps':
        config.reps = positiveInt(value());
        break;
      case '--no-native':
        config.native = false;
        break;
      case '--no-install':
        config.install = false;
        break;
      case '--no-scaling':
        config.scaling = false;
        break;
      case '--out':
        config.out = value();
        break;
      case '--help':
      case '-h':
        throw new Error(USAGE);
      default:
        throw new Error(`unknown option ${arg}\n${USAGE}`);
    }
  }
  return config;
}

/** The targets of issue 5, printed next to the measured values (never asserted). */
export const TARGETS = {
  fullOverBare: 0.95,
  perCoreOverNativeNode: 0.64,
  perCoreOverNativeChromium: 0.72,
  twoWorkerSpeedup: 1.9,
  bipedGenerationSeconds: 2.2,
} as const;

/** `parseArgs` for a command's entry: prints the usage or the error and exits instead of throwing. */
export function parseArgsOrExit(argv: string[], defaultOut: string): BenchConfig {
  try {
    return parseArgs(argv, defaultOut);
  } catch (err) {
    const message = err instanceof Error ? err.message : String(err);
    console.error(message);
    process.exit(message.startsWith('usage:') ? 0 : 2);
  }
}
