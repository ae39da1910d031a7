/**
 * `npm run bench`: episode throughput against native MuJoCo, worker scaling, generation time
 * and memory per worker, for every character. Prints tables and writes bench/results.json
 * (its "node" section; `npm run bench:browser` writes the "browser" one). Figures are
 * printed next to the targets of issue 5, never asserted.
 *
 * Method: each measurement is warmed up (WebAssembly tiers up over the first second or so),
 * then repeated; the tables give the median with [min–max]. The repetitions of bare stepping,
 * full episodes and their replay are interleaved so that a busy machine hits them alike.
 */
import os from 'node:os';
import { getCharacter } from '../src/characters/registry.ts';
import { parseArgsOrExit, TARGETS, type BenchConfig } from './config.ts';
import { machine, machineLines, measureMemory, measureNodeAndNative, type NativeOutcome, type NodeCharacter } from './node-side.ts';
import { writeSection } from './results.ts';
import { fmt, fmtSummary, fmtTarget, meets } from './stats.ts';
import { renderTable, type Table } from './table.ts';
import type { MemoryReport } from './mem-worker.ts';
import { measureCeiling, type CeilingRow } from './ceiling.ts';
import { generationSettings, measureWorkers, type WorkerRow } from './workers.ts';
import { measurePairs, type PairsMeasure } from './pairs.ts';
import { loadMujoco } from '../wasm/mujoco.ts';

const DEFAULT_OUT = new URL('./results.json', import.meta.url).pathname;

export interface TargetCheck {
  measure: string;
  character: string;
  value: number;
  op: '≥' | '≤';
  target: number;
  /** null when not measured, or measured on another configuration than the target's. */
  met: boolean | null;
}

const MiB = 2 ** 20;

async function main(): Promise<void> {
  const config = parseArgsOrExit(process.argv.slice(2), DEFAULT_OUT);
  const log = (line: string) => process.stderr.write(`  … ${line}\n`);
  const started = Date.now();
  const m = machine();
  for (const line of machineLines(m)) console.log(line);
  console.log(`mode: ${config.quick ? 'quick (a smoke run: figures mean little)' : 'full'}; ${config.reps} repetitions after a ${config.warmupSeconds} s warm-up; episodes of ${config.seconds} s; characters ${config.characters.join(', ')}\n`);

  const { node, native } = await measureNodeAndNative(config, log);
  const mj = await loadMujoco();
  const pairs = new Map<string, PairsMeasure>();
  for (const { workload } of node) {
    log(`${workload.character}: explicit contact pairs against the broad phase`);
    const measured = measurePairs(mj, workload, config);
    if (measured) pairs.set(workload.character, measured);
  }
  const memory = new Map<string, MemoryReport>();
  for (const { workload } of node) {
    log(`${workload.character}: memory of one worker`);
    memory.set(workload.character, measureMemory(workload, config.warmupSeconds));
  }
  const scaling = new Map<string, WorkerRow[]>();
  const ceiling = new Map<string, CeilingRow[]>();
  if (config.scaling) {
    for (const { workload } of node) {
      const id = workload.character;
      const spec = getCharacter(id);
      log(`${id}: machine ceiling, ${config.workers.join(', ')} threads of bare stepping at once`);
      ceiling.set(id, await measureCeiling(workload, config.workers, { warmupSeconds: config.warmupSeconds, seconds: config.quick ? 0.2 : 4 }));
      scaling.set(id, await measureWorkers(spec, generationSettings(spec, config.seconds, config.population), config.workers, config.generations, config.quick ? 1 : 40, log));
    }
  }
  m.loadAverageEnd = os.loadavg().map((x) => Math.round(x * 100) / 100);

  const targets = targetChecks(config, node, native, scaling);
  const tables = [steppingTable(config, node, native), pairsTable(config, pairs), episodeTable(config, node, native), ...(config.scaling ? [scalingTable(config, scaling, ceiling)] : []), memoryTable(node, memory)];
  for (const t of tables) console.log(`${renderTable(t)}\n`);
  console.log(`load average at end ${m.loadAverageEnd.join(' ')} (${m.availableParallelism} cores): a load near or above the core count means other jobs shared the machine and the figures are noisy.`);

  writeSection(config.out, 'node', {
    timestamp: new Date().toISOString(),
    wallSeconds: (Date.now() - started) / 1000,
    config,
    machine: m,
    native: native.ok ? { ok: true, python: native.pythonVersion, mujoco: native.mujoco, numpy: native.numpy, installedNow: native.installedNow } : { ok: false, reason: native.reason },
    characters: Object.fromEntries(
      node.map(({ measure }) => [
        measure.character,
        {
          ...measure,
          native: native.ok ? native.characters[measure.character] : null,
          pairs: pairs.get(measure.character) ?? null,
          memory: memory.get(measure.character) ?? null,
          workers: scaling.get(measure.character) ?? [],
          ceiling: ceiling.get(measure.character) ?? [],
        },
      ]),
    ),
    targets,
  });
  console.log(`wrote ${config.out}`);
}

function steppingTable(config: BenchConfig, node: NodeCharacter[], native: NativeOutcome): Table {
  return {
    title: `Bare stepping, one thread: the fixed control sequence (${config.seconds} s × ${config.bareRunsPerRep} per repetition), steps/s`,
    header: ['character', 'WASM (Node)', 'native C (mujoco.rollout)', 'WASM/native', 'µs/step WASM', 'µs/step native', 'end |Δqpos|'],
    rows: node.map(({ measure: r }) => {
      const n = native.ok ? native.characters[r.character] : undefined;
      return [
        r.character,
        fmtSummary(r.bare.stepsPerSecond),
        n ? fmtSummary(n.bare) : '–',
        n ? fmt(n.wasmOverNative) : '–',
        fmt(r.bare.usPerStep),
        n ? fmt(1e6 / n.bare.median) : '–',
        n ? n.finalQposMaxDiff.toExponential(1) : '–',
      ];
    }),
    notes: [
      native.ok ? `native: Python mujoco ${native.mujoco} (numpy ${native.numpy}, Python ${native.pythonVersion}) in ${native.venv}${native.installedNow ? ', installed by this run' : ''}` : `native comparison skipped: ${native.reason}`,
      'The native run of each repetition follows it at once; WASM/native is the median of the repetitions\' ratios.',
      'end |Δqpos|: largest difference of the final joint positions between the WASM and the native run of the same controls.',
    ],
  };
}

function pairsTable(config: BenchConfig, pairs: Map<string, PairsMeasure>): Table {
  return {
    title: `Contacts as explicit pairs against the broad phase: bare stepping of the fixed sequence (${config.seconds} s × ${config.bareRunsPerRep} per repetition), one thread, steps/s`,
    header: ['character', 'broad phase (earlier model)', 'explicit pairs (model now)', 'pairs ÷ broad phase', 'same end state'],
    rows: [...pairs].map(([id, p]) => [id, `${fmtSummary(p.broadPhase)} (${p.earlier})`, fmtSummary(p.pairs), fmt(p.speedup), p.bitExact ? 'yes, bit for bit' : 'NO']),
    notes: [
      'broad phase: the version of the model before session 33, whose contacts the contype/conaffinity filter found (tests/fixtures/models/);',
      '  explicit pairs: the model now, the same contacts listed as <pair>s, so MuJoCo skips its broad phase (the same physics, bit for bit).',
      'One repetition of each in turn; pairs ÷ broad phase is the median of the repetitions\' ratios.',
    ],
  };
}

function episodeTable(config: BenchConfig, node: NodeCharacter[], native: NativeOutcome): Table {
  return {
    title: `Episodes, one thread: ${config.genomes} center-crossing genomes per repetition, ${config.seconds} s episodes`,
    header: ['character', 'episodes/s (default)', 'steps/s (default)', 'steps/ep', 'full-length steps/s', 'replay steps/s', 'full ÷ bare', 'overhead µs/step', 'of it, eligibility test', 'per core ÷ native'],
    rows: node.map(({ measure: r }) => {
      const n = native.ok ? native.characters[r.character] : undefined;
      return [
        r.character,
        fmtSummary(r.episodes.episodesPerSecond),
        fmtSummary(r.episodes.stepsPerSecond),
        fmt(r.episodes.meanSteps),
        fmtSummary(r.full.stepsPerSecond),
        fmtSummary(r.replay.stepsPerSecond),
        `${fmtTarget(r.fullOverBare, '≥', TARGETS.fullOverBare)} [${fmt(r.fullOverBareRange.min)}–${fmt(r.fullOverBareRange.max)}]`,
        `${fmt(r.overhead.usPerStepVsReplay)} (${fmt(r.overhead.usPerStepVsBare)})`,
        fmt(r.overhead.eligibilityUsPerStep),
        n ? fmtTarget(n.fullOverNative, '≥', TARGETS.perCoreOverNativeNode) : '– (no native)',
      ];
    }),
    notes: [
      '(default): the default settings, so a fall ends an episode 0.5 s later; steps/s counts the physics steps simulated.',
      'full-length: fall grace = episode length, so every episode runs all its steps; replay: bare stepping of exactly the controls',
      '  those episodes wrote (the same physics, bit for bit' + (node.every((c) => c.measure.replay.bitExact) ? ', checked' : ' — NOT reproduced on some character') + '), each episode timed next to its replay;',
      '  full ÷ bare = full-length ÷ replay steps/s, median [min–max] of the repetitions\' ratios.',
      'overhead: controller + sensors + fitness per step = full-length − replay µs/step (in brackets: − the fixed-sequence bare µs/step), median of repetitions.',
      '  of it, eligibility test: the CPG\'s free run that each episode begins with, timed alone beside it, ÷ the episode\'s physics steps (µs/step).',
      'per core ÷ native: full-length episode steps/s in one thread ÷ native C steps/s on the same controls (median of the repetitions\' ratios).',
    ],
  };
}

/**
 * A ceiling of at most 1.03 × its threads. More is no core's doing: the host slowed while one
 * thread was timed. (Less may be the machine's own, shared caches or a neighbour: not flagged.)
 */
function steadyCeiling(c: CeilingRow): boolean {
  return c.speedup <= 1.03 * c.threads;
}

function scalingTable(config: BenchConfig, scaling: Map<string, WorkerRow[]>, ceiling: Map<string, CeilingRow[]>): Table {
  const rows: string[][] = [];
  for (const [id, list] of scaling) {
    for (const w of list) {
      const c = ceiling.get(id)?.find((r) => r.threads === w.workers);
      let target = '';
      if (w.workers === 2 && list[0]?.workers === 1) target = `speedup ${fmtTarget(w.speedup, '≥', TARGETS.twoWorkerSpeedup)}`;
      if (id === 'biped' && w.workers === 2) {
        const applies = w.population === 100 && w.seconds === 10;
        target += `${target ? '; ' : ''}s/gen ${applies ? fmtTarget(w.secondsPerGeneration.median, '≤', TARGETS.bipedGenerationSeconds) : `n/a (μ=${w.population}, ${w.seconds} s)`}`;
      }
      rows.push([id, String(w.workers), String(w.population), fmtSummary(w.secondsPerGeneration), fmt(w.evaluationsPerSecond), fmt(w.stepsPerGeneration / w.evaluationsPerGeneration), fmt(w.speedup), `${(100 * w.efficiency).toFixed(0)} %`, `${(100 * w.utilisation).toFixed(1)} %`, fmt(w.workerSpeed), c ? `${fmt(c.speedup)}${steadyCeiling(c) ? '' : ' ⚠'}` : '–', c ? fmt(w.speedup / c.speedup) : '–', `${fmt(w.workerWasmHeapBytes / MiB)} / ${fmt(w.workerJsHeapUsedBytes / MiB)} MiB`, target || '–']);
    }
  }
  return {
    title: `Generations on NodeWorkerPool: ask + evaluate + tell, ${config.seconds} s episodes, median of ${config.generations} generations after a warm-up and generation 0`,
    header: ['character', 'workers', 'μ', 's/generation', 'evals/s', 'steps/eval', 'speedup', 'efficiency', 'busy', 'worker speed', 'machine ceiling', 'speedup ÷ ceiling', 'worker WASM / JS heap', 'target'],
    rows,
    notes: [
      'Every worker count runs the same seed, so the same genomes, each generation on every pool in turn; speedup = 1 worker\'s seconds ÷ these, generation by generation (the same work), median; efficiency = speedup ÷ workers.',
      'evals/s: the children evaluated in the timed generations ÷ their seconds; steps/eval: physics steps per evaluation.',
      'busy: the workers\' seconds evaluating (their own clocks) ÷ (workers × the generations\' seconds); the rest is the pool\'s (messages, the last batch, ask and tell).',
      'worker speed: a worker\'s physics steps per busy second ÷ those of 1 worker, generation by generation, median: below 1 when the workers slow each other down. In each generation, speedup = workers × worker speed × busy ÷ 1 worker\'s busy.',
      `machine ceiling: as many threads stepping the model bare at once, for ${config.quick ? 0.2 : 4} s, ÷ one thread (no evogait code, no pool): what the cores themselves give.`,
      '  ⚠: a ceiling above 1.03 × the threads, which no cores give: the host slowed while one thread was timed, so that',
      '  character\'s scaling was measured on a host whose speed moved, and its speedup says more of the host than of the pool.',
      'worker WASM / JS heap: the largest over the pool\'s workers after the run (NodeWorkerPool.memory(), after a full GC).',
    ],
  };
}

function memoryTable(node: NodeCharacter[], memory: Map<string, MemoryReport>): Table {
  return {
    title: 'Peak memory per worker thread (worker threads in a fresh process, running the episodes above)',
    header: ['character', 'WASM heap', 'V8 heap (peak)', 'V8 external', 'RSS, 1st worker', 'RSS, 2nd worker', 'allocated, full-length', 'allocated, default episode'],
    rows: node.map(({ measure: r }) => {
      const mem = memory.get(r.character);
      const mib = (b: number | undefined) => (b === undefined ? '–' : `${fmt(b / MiB)} MiB`);
      const bytes = (b: number | undefined, unit: string) => (b === undefined ? '–' : `${fmt(b)} ${unit}`);
      return [r.character, mib(mem?.wasmHeapBytes), mib(mem?.v8HeapPeakBytes), mib(mem?.externalBytes), mib(mem?.rssBytes), mib(mem?.rssSecondWorkerBytes), bytes(mem?.allocatedBytesPerStep, 'B/step'), bytes(mem && mem.allocatedBytesPerEpisode / 1024, 'kB')];
    }),
    notes: [
      "WASM heap: the worker's WebAssembly memory (heapBytes); V8 heap: its JavaScript heap; external includes the WASM heap;",
      'RSS, 1st worker: rise of a fresh process\'s peak RSS once one worker ran (the thread, its tsx loader, MuJoCo compiled, the model);',
      'RSS, 2nd worker: what a second worker running beside it adds (another fresh process with two).',
      "allocated: the worker's JavaScript heap allocation (its young generation's growth) over a full-length episode, per physics step,",
      '  and over a default episode (a fall ends it), once the code is optimised; median over the genomes. Per step, it includes',
      '  what an episode allocates once (the network, the fitness, the result) and the reads of MuJoCo\'s warning counters (every 1000 steps).',
    ],
  };
}

function targetChecks(config: BenchConfig, node: NodeCharacter[], native: NativeOutcome, scaling: Map<string, WorkerRow[]>): TargetCheck[] {
  const checks: TargetCheck[] = [];
  const add = (measure: string, character: string, value: number, op: '≥' | '≤', target: number, applies = true) =>
    checks.push({ measure, character, value, op, target, met: applies ? meets(value, op, target) : null });
  for (const { measure: r } of node) {
    add('full-episode throughput ÷ bare stepping', r.character, r.fullOverBare, '≥', TARGETS.fullOverBare);
    add('full episodes per core ÷ native C bare stepping (Node)', r.character, native.ok ? native.characters[r.character].fullOverNative : NaN, '≥', TARGETS.perCoreOverNativeNode);
  }
  for (const [id, list] of scaling) {
    const two = list.find((w) => w.workers === 2);
    if (two && list[0].workers === 1) add('2 workers ÷ 1 worker (the same generations)', id, two.speedup, '≥', TARGETS.twoWorkerSpeedup);
    if (id === 'biped' && two) add('biped generation seconds (μ = 100, 10 s episodes, 2 workers)', id, two.secondsPerGeneration.median, '≤', TARGETS.bipedGenerationSeconds, two.population === 100 && two.seconds === 10 && !config.quick);
  }
  return checks;
}

await main();
