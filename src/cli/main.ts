#!/usr/bin/env node
/**
 * `evogait`, the headless command line: evolve a gait, replay a genome, export its motion, run the bench.
 * From a checkout: `npm run evogait -- <command> …`, or `npm run evolve -- …`.
 */
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import os from 'node:os';
import { fileURLToPath } from 'node:url';
import { Command, InvalidArgumentError, Option } from 'commander';
import { characterIds, getCharacter, modelChangeOf } from '../characters/registry.ts';
import { applyPreset } from '../characters/presets.ts';
import { COMMANDS } from '../core/fitness.ts';
import { quote } from '../core/quote.ts';
import { DEFAULT_SETTINGS, SETTINGS_SCHEMA, cloneSettings, numberFromText, validateSettings, withSetting, withSettings, type Settings } from '../core/settings.ts';
import { EvolutionRun, continueRun, type Progress, type RunStopReason, type SavedRun } from '../evaluate/evolution.ts';
import { NodeWorkerPool } from '../evaluate/node-pool.ts';
import { InlineEvaluator } from '../evaluate/inline.ts';
import { MAX_WORKERS } from '../evaluate/types.ts';
import { nodeCharacterSource, readModelXml } from '../characters/model-xml-node.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { progressReporter, runPlan } from './progress.ts';
import { ViewServer, generationMessage, startsMessage, untilStopped } from './serve.ts';
import { formatTerms, readGenomeSource, replay, replayMismatch, writeTrajectory } from './replay.ts';
import { exportMotion } from './export.ts';
import { outputProblem, sameFile, writeReplacing } from './output-path.ts';
import { motionFormatOf } from '../export/format.ts';
import { DEFAULT_MOTION_FPS } from '../export/motion.ts';
import { checkedRun, parseRunFile, stringifyRunFile, toRunFile } from '../evaluate/run-file.ts';

// npm runs a package's scripts in the package's folder, and says where it was called from: a
// path typed after `npm run evogait --` means the folder it was typed in, as for any command.
if (process.env.INIT_CWD && ['evogait', 'evolve'].includes(process.env.npm_lifecycle_event ?? '')) process.chdir(process.env.INIT_CWD);

// Output piped into a reader that stops early (`| head`): the reader has what it wanted. The
// command goes on without that stream, to its end: an evolution's product is its run file, a
// replay's the files it was asked for, not the lines on the screen.
for (const stream of [process.stdout, process.stderr]) {
  stream.on('error', (err: NodeJS.ErrnoException) => {
    if (err.code !== 'EPIPE' && err.code !== 'ERR_STREAM_DESTROYED') throw err; // (the second: a write that followed it)
    stream.write = (() => true) as typeof stream.write;
  });
}

const program = new Command('evogait')
  .description('Evolve locomotion for simulated characters (MuJoCo, CPG networks, an evolution strategy).')
  .showHelpAfterError('(run with --help for usage)')
  .configureOutput({ outputError: (text, write) => write(text) })
  // Every input refused before any work exits 2, commander's own refusals (an unknown option, a
  // bad value) as ours; 1 is kept for a run or replay that failed.
  .exitOverride((err) => process.exit(err.exitCode === 0 ? 0 : 2));

// Flags are read as settings are (numberFromText): decimal text only, so not '' (which Number()
// reads as 0), hex or Infinity.
const integer = (name: string, min: number, max = Infinity) => (value: string) => {
  const n = numberFromText(value);
  if (!Number.isInteger(n) || n < min || n > max) throw new InvalidArgumentError(`${name} must be an integer ${max === Infinity ? `≥ ${min}` : `from ${min} to ${max}`}; got ${quote(value)}`);
  return n;
};

const positiveNumber = (name: string) => (value: string) => {
  const n = numberFromText(value);
  if (!Number.isFinite(n) || n <= 0) throw new InvalidArgumentError(`${name} must be a number > 0; got ${quote(value)}`);
  return n;
};

const port = (name: string) => (value: string) => {
  const n = numberFromText(value);
  if (!Number.isInteger(n) || n < 1 || n > 65535) throw new InvalidArgumentError(`${name} must be a port number from 1 to 65535; got ${quote(value)}`);
  return n;
};

/** A stop signal this long after the first (ms) stops an evolution at once, not after its generation. */
const FORCE_STOP_AFTER_MS = 2000;

/** Motion export's frame rates: at most one frame a physics step is kept, whatever is asked. */
const FPS_RANGE = 'a number from 1 to 1000';

const evolveCommand = program
  .command('evolve')
  .description('evolve a controller and write the run to a JSON file')
  .addOption(new Option('--character <id>', 'character to evolve').choices(characterIds).default(DEFAULT_SETTINGS.character))
  .option('--workers <n>', 'worker threads (0 = evaluate in this thread)', integer('--workers', 0, MAX_WORKERS), Math.max(1, os.availableParallelism()))
  .option('--out <file>', 'where to write the run (rewritten after every generation, so it can be resumed; default run.json, or the file resumed)')
  .option('--overwrite', 'replace the --out file if it exists (otherwise an existing file is refused, so that no run is lost)')
  .option('--resume <file>', 'continue the run saved in this file (its settings; --generations may raise the cap)')
  .option('--max-minutes <m>', 'stop once the run has taken this much wall time in all (a resumed run\'s earlier time counts), after the generation in flight (the run file records the generations it reached)', positiveNumber('--max-minutes'))
  .option('--deadline <ms>', "abandon and retry a batch that runs longer than this (0 = never); a generation's first batch holds 1 ÷ (2 × workers) of its individuals", integer('--deadline', 0), 0)
  .option('--serve <port>', 'serve the run live to browser views at ws://127.0.0.1:PORT (the app\'s view.html?serve=ws://127.0.0.1:PORT); after the run it goes on serving until Ctrl-C', port('--serve'))
  .option('--quiet', 'no progress output')
  .option('--no-preset', "start from the bare defaults, not the character × command preset");
for (const [name, spec] of Object.entries(SETTINGS_SCHEMA)) {
  if (name === 'character') continue;
  const flag = spec.kind === 'flag' ? `--${name} <true|false>` : `--${name} <value>`;
  const option = new Option(flag, spec.help);
  if (spec.kind === 'choice') option.choices(spec.choices.map(String));
  evolveCommand.addOption(option);
}

evolveCommand.action(async (opts: Record<string, unknown>, cmd: Command) => {
  const resumed = opts.resume ? loadRun(opts.resume as string, opts, cmd) : undefined;
  const settings = resumed?.settings ?? settingsFromFlags(opts, cmd);
  const out = (opts.out as string | undefined) ?? (opts.resume as string | undefined) ?? 'run.json';
  const inPlace = opts.resume !== undefined && sameFile(out, opts.resume as string);
  const outProblem = outputProblem('--out', out, inPlace || opts.overwrite === true, `evolve would replace it: give another --out, --resume ${out} to go on with that run, or --overwrite to replace it`);
  if (outProblem) fail(outProblem);
  // The model as the spec records it, here: a worker that finds it changed fails every evaluation, and a run of those says nothing.
  try {
    readModelXml(getCharacter(settings.character));
  } catch (err) {
    fail(err instanceof Error ? err.message : String(err));
  }
  const refused = EvolutionRun.refusal(settings, getCharacter(settings.character), resumed);
  if (refused) fail(refused);
  let server: ViewServer | undefined;
  if (opts.serve !== undefined) {
    try {
      server = await ViewServer.start(opts.serve as number);
    } catch (err) {
      fail(err instanceof Error ? err.message : String(err));
    }
    console.log(`serving the run to views at ${server.url}`);
  }
  const evaluator = opts.workers === 0
    ? new InlineEvaluator(await loadMujoco(), nodeCharacterSource)
    : new NodeWorkerPool({ workers: opts.workers as number, deadlineMs: opts.deadline as number });
  const progress = progressReporter(runPlan(settings), !opts.quiet);
  const abort = new AbortController();
  // Ctrl-C, or a terminate signal (a job stopped, `kill`): the run stops after the generation in
  // flight, writes its file and tells the views. The same signal again within a few seconds is the
  // same request (`npm run` passes a Ctrl-C on beside the terminal's own); one later stops at once.
  let stopAsked = 0;
  const onStopSignal = (): void => {
    if (stopAsked === 0) {
      stopAsked = Date.now();
      abort.abort();
    } else if (Date.now() - stopAsked > FORCE_STOP_AFTER_MS) {
      process.stderr.write(`stopped at once, the generation in flight lost: ${out} holds the generations before it, if it was written\n`);
      process.exit(130);
    }
  };
  process.on('SIGINT', onStopSignal);
  process.on('SIGTERM', onStopSignal);
  try {
    const spec = getCharacter(settings.character);
    // Competing starts report their generations but write no file: there is no run yet to resume.
    // Views hear how far they are, and get the kept start's generations once they are decided.
    const startsProgress: Progress[] = [];
    const onStartGeneration = (p: Progress) => {
      progress.update(p);
      if (!server) return;
      startsProgress.push(p);
      // Until the starts are decided a view has no run to follow: it is told how far they are.
      if (p.start !== undefined) server.publish(startsMessage(settings, p));
    };
    const cap = opts.maxMinutes !== undefined ? { maxWallSeconds: 60 * (opts.maxMinutes as number) } : {};
    const run = resumed ? EvolutionRun.resume(resumed, spec, evaluator) : await EvolutionRun.start(settings, spec, evaluator, { signal: abort.signal, onGeneration: onStartGeneration, ...cap });
    // The last one is the run's first report below.
    for (const p of startsProgress.filter((q) => q.start === run.startIndex).slice(0, -1)) server?.publish(generationMessage(settings, p));
    // The file is rewritten after every generation (atomically), so an interrupted run resumes.
    const save = (stopReasons: RunStopReason[]) => writeReplacing(out, stringifyRunFile(toRunFile(run.result(stopReasons), evaluator.workers)));
    const result = await continueRun(run, {
      signal: abort.signal,
      ...cap,
      onGeneration: (p) => {
        progress.update(p);
        save([]);
        server?.publish(generationMessage(settings, p));
      },
    });
    progress.stop();
    save(result.stopReasons);
    server?.publish({ kind: 'end', reasons: result.stopReasons.map((r) => r.message) });
    const s = result.stats;
    console.log(`${settings.character} · ${settings.fitness.command} · seed ${settings.seed}: best fitness ${result.best.fitness.toFixed(4)} after ${result.history.length - 1} generations`);
    console.log(`stopped: ${result.stopReasons.map((r) => r.message).join('; ')}`);
    console.log(`${s.evaluations} evaluations, ${s.physicsSteps} physics steps in ${s.wallSeconds.toFixed(1)} s (${(s.evaluations / s.wallSeconds).toFixed(1)} evaluations/s)`);
    if (result.validation) {
      const v = result.validation;
      const pick = v.candidates[v.chosen];
      console.log(`validation: ${v.candidates.length} series leaders on ${v.trials} held-out starts; kept the leader of generation ${pick.generation} (${pick.validation.toFixed(4)})`);
    }
    // A run none of whose evaluations succeeded has a first genome but no score for it.
    console.log(Number.isFinite(result.best.fitness) ? `best: travelled ${result.best.terms.distance.toFixed(2)} m, ${result.best.terms.fell ? 'fell' : 'did not fall'}, ${result.best.terms.steps} steps` : 'best: none, no evaluation succeeded');
    console.log(`wrote ${out}`);
    const failed = result.stopReasons.find((r) => r.reason === 'allFailed');
    if (failed) {
      process.stderr.write(`error: the run stopped: ${failed.message}\n`);
      process.exitCode = 1;
    }
  } finally {
    progress.stop();
    await evaluator.close();
    if (server && abort.signal.aborted) await server.close();
  }
  // Views that open after the run still get all of it, until the user stops the command.
  if (server && !abort.signal.aborted) {
    console.log(`the run is over; still serving it at ${server.url} (Ctrl-C stops)`);
    await untilStopped();
    await server.close();
  }
});

program
  .command('replay')
  .description('re-run a genome and print its fitness terms')
  .argument('<source>', 'a run.json file, a genome URL, or a #genome=… fragment')
  .option('--trajectory <file>', 'also write {timestep, model, qpos, ctrl} per step to this JSON file')
  .option('--export <file>', 'also write the motion for animation software: .glb (glTF 2.0, meshes + animation) or .bvh (skeleton)')
  .option('--fps <n>', `frames per second of --export, ${FPS_RANGE} (the nearest whole number of physics steps per frame)`, String(DEFAULT_MOTION_FPS))
  .action((source: string, opts: { trajectory?: string; export?: string; fps: string }) => replayCommand(source, opts));

program
  .command('export')
  .description('replay a genome and write its motion for animation software (as replay --export)')
  .argument('<source>', 'a run.json file, a genome URL, or a #genome=… fragment')
  .argument('<file>', 'where to write it: .glb (glTF 2.0, meshes + animation) or .bvh (skeleton)')
  .option('--fps <n>', `frames per second, ${FPS_RANGE} (the nearest whole number of physics steps per frame)`, String(DEFAULT_MOTION_FPS))
  .action((source: string, file: string, opts: { fps: string }) => replayCommand(source, { export: file, fps: opts.fps }));

program
  .command('bench')
  .description('run the benchmark (npm run bench; --help lists its options)')
  .allowUnknownOption()
  .helpOption(false)
  .argument('[options...]', 'passed on to bench/run.ts')
  .action((args: string[]) => {
    // A program of its own (it measures this machine from a fresh process), so run, not imported.
    const bench = fileURLToPath(new URL('../../bench/run.ts', import.meta.url));
    // tsx by its resolved path, so that it is found from any working directory.
    const child = spawnSync(process.execPath, ['--import', import.meta.resolve('tsx'), bench, ...args], { stdio: 'inherit' });
    if (child.error) fail(`cannot start the bench: ${child.error.message}`);
    process.exit(child.status ?? 1);
  });

/** `replay` and `export`: the fitness terms, then the trajectory and the motion where asked for. */
async function replayCommand(source: string, opts: { trajectory?: string; export?: string; fps: string }): Promise<void> {
  const format = opts.export === undefined ? undefined : motionFormatOf(opts.export);
  if (format && !format.ok) fail(format.error);
  const fps = numberFromText(opts.fps);
  if (!(fps >= 1 && fps <= 1000)) fail(`--fps must be ${FPS_RANGE}; got ${quote(opts.fps)}`);
  const outputs: [string, string][] = [];
  if (opts.trajectory !== undefined) outputs.push(['--trajectory', opts.trajectory]);
  if (opts.export !== undefined) outputs.push(['--export', opts.export]);
  for (const [flag, path] of outputs) {
    if (sameFile(path, source)) fail(`${flag} ${path} is the file being replayed; give another file`);
    const problem = outputProblem(flag, path, true);
    if (problem) fail(problem);
  }
  if (outputs.length === 2 && sameFile(outputs[0][1], outputs[1][1])) fail('--trajectory and --export name the same file; give two');
  const input = readGenomeSource(source);
  if (!input.ok) fail(input.error);
  const { settings, genome } = input.value;
  let replayed;
  try {
    replayed = await replay(settings, genome, { trajectory: Boolean(opts.trajectory), ...(opts.export ? { motionFps: fps } : {}) });
  } catch (err) {
    fail(`cannot replay this genome: ${err instanceof Error ? err.message : String(err)}`);
  }
  console.log(`${settings.character} · ${settings.fitness.command} · ${settings.controller.neurons} CPG neurons · ${genome.length} genes`);
  console.log(formatTerms(replayed.result));
  const changed = modelChangeOf(settings.character, input.value.model);
  if (changed) console.warn(`warning: ${changed}`);
  const mismatch = replayMismatch(replayed.result.terms, input.value.recorded);
  if (mismatch) console.warn(`warning: ${mismatch}`);
  if (input.value.unscored) console.warn(`note: the run in ${source} scored no genome (every evaluation failed): this is its first, replayed with nothing to compare`);
  if (opts.trajectory && replayed.trajectory) {
    writeTrajectory(opts.trajectory, replayed.trajectory);
    console.log(`wrote ${opts.trajectory} (${replayed.trajectory.qpos.length} steps)`);
  }
  if (opts.export && format?.ok && replayed.motion) {
    let written;
    try {
      written = await exportMotion(replayed.motion, format.value, opts.export);
    } catch (err) {
      fail(`cannot export the motion to ${opts.export}: ${err instanceof Error ? err.message : String(err)}`);
    }
    console.log(`wrote ${opts.export} (${written.frames} frames at ${Number(written.fps.toFixed(3))} fps, ${written.bytes} bytes)`);
  }
}

/** Flags → settings, each value checked against the schema; errors name the flag and its range. */
function settingsFromFlags(opts: Record<string, unknown>, cmd: Command): Settings {
  let settings = cloneSettings(DEFAULT_SETTINGS);
  settings.character = opts.character as string;
  if (opts.preset !== false) {
    // The preset of the character × command first (the command may come from a flag), then every flag over it.
    const command = COMMANDS.find((c) => c === opts.command); // a bad one is refused below, with its choices
    if (command) settings.fitness.command = command;
    const preset = applyPreset(settings);
    if (!preset.ok) cmd.error(`error: ${preset.error}`, { exitCode: 2 });
    settings = preset.value;
  }
  const flags = Object.keys(SETTINGS_SCHEMA).flatMap((name) => (opts[camel(name)] === undefined ? [] : [[name, opts[camel(name)]] as const]));
  const next = withSettings(settings, flags);
  if (!next.ok) cmd.error(`error: --${next.error}`, { exitCode: 2 });
  settings = next.value;
  const checked = validateSettings(settings, characterIds);
  if (!checked.ok) cmd.error(`error: ${checked.error}`, { exitCode: 2 });
  return checked.value;
}

/** A bad input, not a usage error: one line, exit code 2, no help text and no stack trace. */
function fail(message: string): never {
  process.stderr.write(`error: ${message}\n`);
  process.exit(2);
}

/** A saved run to resume; only the generation cap may change. */
function loadRun(path: string, opts: Record<string, unknown>, cmd: Command): SavedRun {
  // --character and --no-preset have defaults, so only their source tells whether they were given.
  const given = (name: string) => (name === 'character' || name === 'preset' ? cmd.getOptionValueSource(name) === 'cli' : opts[camel(name)] !== undefined);
  const fixed = ['character', ...Object.keys(SETTINGS_SCHEMA), 'preset'].filter((name) => name !== 'generations' && given(name)).map((name) => (name === 'preset' ? 'no-preset' : name));
  if (fixed.length) cmd.error(`error: a resumed run keeps its settings; drop --${fixed.join(', --')}`, { exitCode: 2 });
  let text: string;
  try {
    text = readFileSync(path, 'utf8');
  } catch (err) {
    fail(`cannot read ${path}: ${err instanceof Error ? err.message : String(err)}`);
  }
  const parsed = parseRunFile(text, characterIds);
  if (!parsed.ok) fail(`${path}: ${parsed.error}`);
  if (!parsed.value.state) fail(`${path} holds no strategy state to resume from`);
  const { character } = parsed.value.settings;
  const checked = checkedRun(parsed.value, getCharacter(character));
  if (!checked.ok) fail(`${path}: ${checked.error}`);
  const changed = modelChangeOf(character, parsed.value.model);
  // Not refused: its scores so far are the old model's, and the new generations will be scored on this one.
  if (changed) console.warn(`warning: the run in ${path}: ${changed}; it goes on with this one`);
  const saved = checked.value!; // there is a state, checked above
  if (opts.generations !== undefined) {
    const next = withSetting(saved.settings, 'generations', opts.generations);
    if (!next.ok) cmd.error(`error: --${next.error}`, { exitCode: 2 });
    const reached = saved.state.generation;
    if (next.value.evolution.maxGenerations < reached) {
      cmd.error(`error: --generations ${next.value.evolution.maxGenerations} is below the generation the run in ${path} has reached (${reached}): give more to go on, or replay the file`, { exitCode: 2 });
    }
    saved.settings = next.value;
  }
  return saved;
}

function camel(name: string): string {
  return name.replace(/-([a-z])/g, (_, c: string) => c.toUpperCase());
}

program.parseAsync(process.argv).catch((err: unknown) => {
  console.error(`error: ${err instanceof Error ? err.message : String(err)}`);
  process.exit(1);
});
