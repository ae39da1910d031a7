/**
 * The Node parts of the bench that `npm run bench` and `npm run bench:browser` share: the
 * machine, the single-thread measurements, the native comparison and the memory probe.
 */
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import os from 'node:os';
import { fileURLToPath } from 'node:url';
import { createCharacterSim } from '../src/characters/model-xml-node.ts';
import { getCharacter } from '../src/characters/registry.ts';
import { loadMujoco, MUJOCO_VERSION } from '../wasm/mujoco.ts';
import type { BenchConfig } from './config.ts';
import { makeWorkload, measureCharacter, type CharacterMeasure, type RecordedControls, type Workload } from './measure.ts';
import type { MemoryReport, MemoryRequest } from './mem-worker.ts';
import { ensurePython, runNative, VENV_DIR, type NativeCharacter } from './native.ts';
import { summarise, type Summary } from './stats.ts';

export interface Machine {
  cpu: string;
  /** Logical CPUs (os.cpus()). */
  cpus: number;
  /** os.availableParallelism(): the cores this process may use. */
  availableParallelism: number;
  node: string;
  v8: string;
  mujocoWasm: string;
  platform: string;
  totalMemoryBytes: number;
  /** 1, 5 and 15 minute load averages when the bench started: a busy machine makes noisy figures. */
  loadAverageStart: number[];
  loadAverageEnd?: number[];
}

export function machine(): Machine {
  const cpus = os.cpus();
  return {
    cpu: cpus[0]?.model.trim() ?? 'unknown',
    cpus: cpus.length,
    availableParallelism: os.availableParallelism(),
    node: process.version,
    v8: process.versions.v8,
    mujocoWasm: mujocoPackageVersion(),
    platform: `${os.type()} ${os.release()} ${os.arch()}`,
    totalMemoryBytes: os.totalmem(),
    loadAverageStart: os.loadavg().map((x) => Math.round(x * 100) / 100),
  };
}

export function machineLines(m: Machine): string[] {
  return [
    `machine: ${m.cpu}, ${m.cpus} logical CPUs (${m.availableParallelism} available), ${(m.totalMemoryBytes / 2 ** 30).toFixed(1)} GiB, ${m.platform}`,
    `node ${m.node} (V8 ${m.v8}), @mujoco/mujoco ${m.mujocoWasm}; load average at start ${m.loadAverageStart.join(' ')}`,
  ];
}

/** The installed @mujoco/mujoco version, read from its package.json (the door's pin if unreadable). */
function mujocoPackageVersion(): string {
  try {
    const pkg = JSON.parse(readFileSync(new URL('../node_modules/@mujoco/mujoco/package.json', import.meta.url), 'utf8')) as { version: string };
    return pkg.version;
  } catch {
    return MUJOCO_VERSION;
  }
}

export function modelPath(character: string): string {
  return fileURLToPath(new URL(`../public/models/${getCharacter(character).modelFile}`, import.meta.url));
}

export interface NodeCharacter {
  workload: Workload;
  measure: CharacterMeasure;
  recorded: RecordedControls;
}

export interface NativeCharacterResult {
  /** The fixed control sequence, as stepped bare in WebAssembly. */
  bare: Summary;
  /** The controls that the full-length episodes produced. */
  episodes: Summary;
  /** WebAssembly bare ÷ native bare (same sequence): the median of the repetitions' ratios. */
  wasmOverNative: number;
  /** Full-episode steps/s in one WebAssembly thread ÷ native steps/s on the same controls: the median of the repetitions' ratios. */
  fullOverNative: number;
  /** max |qpos_wasm − qpos_native| after the fixed sequence: the two ran the same physics. */
  finalQposMaxDiff: number;
}

export type NativeOutcome =
  | { ok: true; python: string; venv: string; pythonVersion: string; mujoco: string; numpy: string; installedNow: boolean; characters: Record<string, NativeCharacterResult> }
  | { ok: false; reason: string };

/** The native run of one repetition: the fixed sequence and the recorded episode controls. */
function nativeCharacter(workload: Workload, recorded: RecordedControls, passes: number): NativeCharacter {
  const total = recorded.steps.reduce((a, b) => a + b, 0);
  const episodes = new Float64Array(total * workload.nu);
  let at = 0;
  for (const c of recorded.ctrl) {
    episodes.set(c, at);
    at += c.length;
  }
  return {
    id: workload.character,
    model: modelPath(workload.character),
    nu: workload.nu,
    sequences: [
      { name: 'bare', ctrl: Float64Array.from(workload.ctrl), steps: [workload.steps], passes },
      { name: 'episodes', ctrl: episodes, steps: recorded.steps, passes: 1 },
    ],
  };
}

const pairedMedian = (a: number[], b: number[]) => summarise(a.map((x, i) => x / b[i])).median;

/**
 * Every character's workload, measured in this thread; after each repetition, the same
 * repetition natively (Python mujoco, mujoco.rollout), so that both see the machine in the same
 * state and their ratios pair repetition by repetition. `between` runs after each character.
 */
export async function measureNodeAndNative(
  config: BenchConfig,
  log: (line: string) => void,
  between?: (node: NodeCharacter) => Promise<void>,
): Promise<{ node: NodeCharacter[]; native: NativeOutcome }> {
  const mj = await loadMujoco();
  const env = config.native ? ensurePython(mujocoPackageVersion(), { install: config.install, log }) : ({ ok: false, reason: 'skipped by --no-native' } as const);
  if (env.ok) log(`native: mujoco ${env.mujoco} (Python ${env.version}), mujoco.rollout after every repetition`);
  let failure = env.ok ? '' : env.reason;
  let meta = { mujoco: '', numpy: '', python: '' };
  const nativeResults: Record<string, NativeCharacterResult> = {};
  const node: NodeCharacter[] = [];
  for (const id of config.characters) {
    const spec = getCharacter(id);
    const sim = createCharacterSim(mj, spec);
    try {
      const workload = makeWorkload(sim, spec, { seconds: config.seconds, genomes: config.genomes });
      const rates = { bare: [] as number[], episodes: [] as number[] };
      let finalQpos: number[] = [];
      const afterRep =
        env.ok && !failure
          ? (_rep: number, recorded: RecordedControls) => {
              if (failure) return;
              try {
                const r = runNative(env.python, [nativeCharacter(workload, recorded, config.bareRunsPerRep)], 1, config.quick ? 0.02 : 0.3);
                meta = { mujoco: r.mujoco, numpy: r.numpy, python: r.python };
                const seqs = r.characters[id].sequences;
                rates.bare.push(seqs.bare.steps_per_second[0]);
                rates.episodes.push(seqs.episodes.steps_per_second[0]);
                finalQpos = seqs.bare.final_qpos;
              } catch (err) {
                failure = err instanceof Error ? err.message : String(err);
              }
            }
          : undefined;
      const { measure, recorded } = measureCharacter(sim, spec, workload, config, log, afterRep);
      const nc = { workload, measure, recorded };
      node.push(nc);
      if (env.ok && !failure) {
        nativeResults[id] = {
          bare: summarise(rates.bare),
          episodes: summarise(rates.episodes),
          wasmOverNative: pairedMedian(measure.perRep.bare, rates.bare),
          fullOverNative: pairedMedian(measure.perRep.full, rates.episodes),
          finalQposMaxDiff: Math.max(...finalQpos.map((q, i) => Math.abs(q - measure.bare.finalQpos[i]))),
        };
      }
      await between?.(nc);
    } finally {
      sim.dispose();
    }
  }
  const native: NativeOutcome =
    env.ok && !failure
      ? { ok: true, python: env.python, venv: VENV_DIR, pythonVersion: meta.python || env.version, mujoco: meta.mujoco || env.mujoco, numpy: meta.numpy, installedNow: env.installed, characters: nativeResults }
      : { ok: false, reason: failure };
  return { node, native };
}

/** What a failed child process said: its error's line, not Node's version line that ends a crash's output. */
function why(r: { status: number | null; signal: NodeJS.Signals | null; stderr: string; error?: Error }): string {
  const lines = (r.stderr ?? '').split('\n').map((l) => l.trim()).filter((l) => l && !/^Node\.js v/.test(l));
  const error = lines.find((l) => /^\w*(Error|Exception)\b/.test(l)) ?? lines.at(-1);
  const end = r.signal ? `killed by ${r.signal}` : `exit status ${r.status}`;
  return [r.error?.message, error, end].filter(Boolean).join('; ');
}

/**
 * Runs episodes in one worker thread of a fresh Node process, then in two at once in another,
 * and reports the heaps and the RSS of the first worker and what a second one adds.
 */
export function measureMemory(workload: Workload, warmupSeconds: number): MemoryReport {
  const script = fileURLToPath(new URL('./mem-child.ts', import.meta.url));
  const probe = (workers: number): MemoryReport => {
    const request: MemoryRequest & { workers: number } = { character: workload.character, settings: workload.settings, genomes: workload.genomes, warmupSeconds, workers };
    const r = spawnSync(process.execPath, ['--import', 'tsx', script], { input: JSON.stringify(request), encoding: 'utf8', timeout: 300_000 });
    if (r.status !== 0) throw new Error(`memory probe (${workers} worker${workers > 1 ? 's' : ''}) failed: ${why(r)}`);
    return JSON.parse(r.stdout) as MemoryReport;
  };
  const one = probe(1);
  const two = probe(2);
  return { ...one, rssSecondWorkerBytes: (two.rssBytes ?? NaN) - (one.rssBytes ?? NaN) };
}
