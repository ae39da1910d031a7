/**
 * `npm run experiments`: reruns the results table of EXPERIMENTS.md from seeds.
 *
 *   npm run experiments                   # every character × variant, 5 seeds, the presets' budgets
 *   npm run experiments -- --quick        # 2 seeds of small, short runs: the pipeline in minutes
 *   npm run experiments -- --kept-only    # the table of the runs made so far, computing none
 *
 * Each run is kept in <out>/runs/ and reused by a later invocation with identical settings
 * and the same character model (or a version of it that steps the same, bit for bit) whose
 * best, assessed again, gives the very verdict it recorded, and whose first generations,
 * evolved again, the very scores (so an interrupted table continues, but not on changed code),
 * unless --fresh. The
 * table goes between the markers of EXPERIMENTS.md (full mode), into <out>/RESULTS.md (quick
 * mode) or into --table FILE; plots go to <out>/plots/.
 */
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { Command, InvalidArgumentError, Option } from 'commander';
import { characterIds, getCharacter, isSameModel, modelFingerprintOf } from '../src/characters/registry.ts';
import { createCharacterSim } from '../src/characters/model-xml-node.ts';
import { validateSettings } from '../src/core/settings.ts';
import { NodeWorkerPool } from '../src/evaluate/node-pool.ts';
import { stringifyRunFile, toRunFile } from '../src/evaluate/run-file.ts';
import type { Sim } from '../src/sim/sim.ts';
import { loadMujoco } from '../wasm/mujoco.ts';
import { commitLabel } from './commit-label.ts';
import { fitnessPlot, notYetMade, provenance, runTable, summaryTable } from './report.ts';
import type { Footfall } from '../src/sim/assess.ts';
import { checkKeptRun, planSettings, runOne, type RunPlan, type RunRecord } from './run-one.ts';
import { VARIANTS, getVariant } from './variants.ts';

const list = (known: readonly string[]) => (value: string) => {
  const items = value.split(',').map((x) => x.trim()).filter(Boolean);
  for (const x of items) if (!known.includes(x)) throw new InvalidArgumentError(`'${x}' is not one of ${known.join(', ')}`);
  return items;
};
const positive = (value: string) => {
  const n = Number(value);
  if (!Number.isInteger(n) || n < 0) throw new InvalidArgumentError('expected a whole number ≥ 0');
  return n;
};

const program = new Command('experiments')
  .description('rerun the results table of EXPERIMENTS.md from seeds')
  .option('--quick', 'small, short runs (2 seeds, μ = 20, 24 generations): the whole pipeline in minutes')
  .option('--characters <list>', 'characters', list(characterIds), [...characterIds])
  .option('--variants <list>', 'variants', list(VARIANTS.map((v) => v.id)), VARIANTS.map((v) => v.id))
  .option('--seeds <n>', 'seeds 1 … n (default 5, quick 2)', positive)
  .option('--workers <n>', 'worker threads per run', positive, 2)
  .option('--out <dir>', 'where runs, plots and (quick) the table go (default experiments/results, quick experiments/quick)')
  .addOption(new Option('--fresh', 'rerun every run, even one already in <out>/runs with identical settings').conflicts('keptOnly'))
  .option('--kept-only', 'compute none: the table of the runs already made (a full table is made over several sessions; this shows it so far)')
  .option('--table <file>', 'where the table goes (default: between the markers of EXPERIMENTS.md; quick: <out>/RESULTS.md)')
  .option('--ship', "write the best default run of each character as public/genomes/<character>-forward.json")
  .parse();

const opts = program.opts<{ quick?: boolean; characters: string[]; variants: string[]; seeds?: number; workers: number; out?: string; table?: string; fresh?: boolean; keptOnly?: boolean; ship?: boolean }>();
const quick = !!opts.quick;
const seeds = opts.seeds ?? (quick ? 2 : 5);
const outDir = opts.out ?? (quick ? 'experiments/quick' : 'experiments/results');
// A preset's independent starts get a third of the quick run each, not all of it.
const QUICK_OVERRIDES = { population: 20, generations: 24, 'stall-window': 10000, 'starts-generations': 8 };
const tableFile = opts.table ?? (quick ? path.join(outDir, 'RESULTS.md') : 'EXPERIMENTS.md');

const commit = commitLabel(process.cwd(), [tableFile, outDir]);

/** A record's run file (the CLI's format: the best's genome, for replays and the kept-run check). */
const runFilePath = (recordFile: string) => recordFile.replace(/\.json$/, '.run.json');
/** Where a plan's record is kept. */
const recordPath = ({ character, variant, seed }: RunPlan) => path.join(outDir, 'runs', `${character}-${variant}-seed${seed}.json`);

const plans: RunPlan[] = [];
// A variant that is its character's preset would repeat the default row: CPG 3 is every
// preset's but the biped's, whose CPG 4 is then its default.
const repeats: string[] = [];
for (const character of opts.characters)
  for (const variant of opts.variants) {
    const planOf = (seed: number, v = variant): RunPlan => ({ character, command: 'forward', variant: v, seed, overrides: quick ? QUICK_OVERRIDES : {}, workers: opts.workers });
    if (variant !== 'default' && JSON.stringify(planSettings(planOf(1))) === JSON.stringify(planSettings(planOf(1, 'default')))) {
      repeats.push(`${character} × ${variant}`);
      continue;
    }
    for (let seed = 1; seed <= seeds; seed++) plans.push(planOf(seed));
  }
if (repeats.length) console.log(`left out, as the default rows: ${repeats.join(', ')}`);

mkdirSync(path.join(outDir, 'runs'), { recursive: true });
mkdirSync(path.join(outDir, 'plots'), { recursive: true });
const mj = await loadMujoco();
// The kept-run check's Sims, one per character (building one costs about 0.2 s).
const keptSims = new Map<string, Sim>();
function keptSim(character: string): Sim {
  let sim = keptSims.get(character);
  if (!sim) keptSims.set(character, (sim = createCharacterSim(mj, getCharacter(character))));
  return sim;
}
// The kept-run check's workers, started at the first kept run and shared by all.
let keptPool: NodeWorkerPool | undefined;
const records: RunRecord[] = [];
// Each best's footfall, from the assessment that gave or checked its verdict: the table's gait names.
const footfalls = new Map<RunRecord, Footfall>();
const missing: RunPlan[] = [];
const started = performance.now();
let computed = 0;
for (const [i, plan] of plans.entries()) {
  const file = recordPath(plan);
  const settings = planSettings(plan);
  // A run evolved on another model is not reused (the biped's hips moved in session 8); one
  // made on a version that steps the same bit for bit is (model-equivalence.test.ts).
  const model = modelFingerprintOf(plan.character);
  if (!opts.fresh && existsSync(file)) {
    const kept = JSON.parse(readFileSync(file, 'utf8')) as RunRecord;
    // A setting added since the run was made is absent from its record: read it as everywhere
    // else, at its default, or no run made before a new setting would ever be kept again.
    const keptSettings = validateSettings(kept.settings);
    if (keptSettings.ok && JSON.stringify(keptSettings.value) === JSON.stringify(settings) && isSameModel(plan.character, kept.model)) {
      const runFile = runFilePath(file);
      keptPool ??= new NodeWorkerPool({ workers: opts.workers });
      const check = await checkKeptRun(keptSim(plan.character), keptPool, { ...kept, settings }, existsSync(runFile) ? readFileSync(runFile, 'utf8') : undefined);
      if (check.ok) {
        records.push(kept);
        footfalls.set(kept, check.value);
        console.log(`[${i + 1}/${plans.length}] ${plan.character} × ${plan.variant}, seed ${plan.seed}: kept from ${file}`);
        continue;
      }
      console.log(`[${i + 1}/${plans.length}] ${plan.character} × ${plan.variant}, seed ${plan.seed}: not kept: ${check.error}`);
    }
  }
  if (opts.keptOnly) {
    missing.push(plan);
    continue;
  }
  console.log(`[${i + 1}/${plans.length}] ${plan.character} × ${getVariant(plan.variant).id}, seed ${plan.seed} …`);
  const { record, result, footfall } = await runOne(mj, plan, console.log);
  computed++;
  const f = record.final;
  console.log(
    `  ${record.history.length - 1} generations, ${record.stats.wallSeconds.toFixed(0)} s: distance ${f.distance.toFixed(2)} m, heading ${f.headingError.toFixed(1)}°, ` +
      `period ${f.period.toFixed(2)} s, ${f.noPenalty ? 'no penalty' : 'penalty'}, disturbed ${f.perturbed.map((d) => d.toFixed(1)).join('/')} → ${f.success ? 'SUCCESS' : 'no'}`,
  );
  const made = { ...record, commit, model };
  writeFileSync(file, JSON.stringify(made, null, 1));
  // Without the strategy state (`--resume`'s, 290 KB in a biped run): the full table's runs are
  // committed, so that it can be made over several sessions, and 135 come to about 17 MB.
  const { state: _state, ...runFile } = toRunFile(result, plan.workers);
  writeFileSync(runFilePath(file), stringifyRunFile(runFile));
  records.push(made);
  footfalls.set(made, footfall);
}
for (const sim of keptSims.values()) sim.dispose();
await keptPool?.close();
const minutes = (performance.now() - started) / 60000;

// A character none of whose runs is made yet (--kept-only) has no plot.
const plotted = opts.characters.filter((c) => records.some((r) => r.plan.character === c));
for (const character of plotted) {
  writeFileSync(path.join(outDir, 'plots', `${character}.svg`), await fitnessPlot(character, records));
}

const machine = `${os.cpus()[0]?.model.trim() ?? 'unknown CPU'}, ${os.availableParallelism()} cores, Node ${process.version}`;
const header = [
  `Made by \`npm run experiments${process.argv.length > 2 ? ` -- ${process.argv.slice(2).join(' ')}` : ''}\` at commit ${commit} on ${new Date().toISOString().slice(0, 10)}${opts.keptOnly ? '' : `; ${machine}`}; ` +
    (opts.keptOnly
      ? `${records.length} of ${plans.length} runs made so far, kept from earlier invocations with identical settings and models, their bests replaying and their first generations evolving again as recorded; none computed in this one. ${notYetMade(missing)} `
      : `${opts.workers} workers per run; ${computed} of ${plans.length} runs computed in this invocation (${minutes.toFixed(1)} min), the others kept from earlier ones with identical settings and models, their bests replaying and their first generations evolving again as recorded. `) +
    `${records.length ? provenance(records) : ''} Wall times are those of the machine each run was made on.`,
  '',
  `Success = the best individual of the run travels ≥ 3 m along the target in a 10 s episode, never enters a penalty state, touches down rhythmically ` +
    `(≥ 6 touchdowns, no second without one), and from 5 disturbed starts (joint offsets ±5 % of range, a 0.2 m/s push) still travels ≥ 3 m in 4; ` +
    `the quadruped also ends within 10° of the target's heading. Generations to success: the first generation whose best met all of it.`,
].join('\n');
const plotLinks = plotted.map((c) => `![${c}](${path.relative(path.dirname(tableFile), path.join(outDir, 'plots', `${c}.svg`))})`).join('\n');
const body = `${header}\n\n${summaryTable(records, footfalls)}\n\n### Every run\n\n${runTable(records, footfalls)}\n\n### Fitness per generation\n\n${plotLinks}\n`;

if (tableFile !== 'EXPERIMENTS.md') {
  writeFileSync(tableFile, `# ${quick ? 'Quick experiments' : 'Experiments'}\n\n${body}`);
  console.log(`wrote ${tableFile} and ${path.join(outDir, 'plots')}/`);
} else {
  const doc = readFileSync('EXPERIMENTS.md', 'utf8');
  const begin = '<!-- results:begin -->';
  const end = '<!-- results:end -->';
  const a = doc.indexOf(begin);
  const b = doc.indexOf(end);
  if (a < 0 || b < a) throw new Error(`EXPERIMENTS.md lacks the ${begin} … ${end} markers`);
  writeFileSync('EXPERIMENTS.md', `${doc.slice(0, a + begin.length)}\n${body}\n${doc.slice(b)}`);
  console.log('wrote the table into EXPERIMENTS.md and the plots into', path.join(outDir, 'plots'));
}

if (opts.ship) {
  mkdirSync('public/genomes', { recursive: true });
  for (const character of opts.characters) {
    const candidates = records.filter((r) => r.plan.character === character && r.plan.variant === 'default');
    const best = candidates.sort((x, y) => Number(y.final.success) - Number(x.final.success) || y.final.distance - x.final.distance)[0];
    if (!best) continue;
    const source = runFilePath(recordPath(best.plan));
    writeFileSync(`public/genomes/${character}-forward.json`, readFileSync(source, 'utf8'));
    console.log(`shipped ${source} as public/genomes/${character}-forward.json (${best.final.distance.toFixed(2)} m, ${best.final.success ? 'a success' : 'not a success'})`);
  }
}
