/**
 * The single-thread measurements of the bench, the same code under Node and in a Chromium Web
 * Worker: bare stepping of a fixed control sequence, full episodes (controller, sensors and
 * fitness) of center-crossing genomes, and a bare replay of exactly the controls those
 * episodes produced, so that "episode ÷ bare" compares identical physics.
 *
 * Browser-safe: no Node modules. The caller owns the Sim and the MuJoCo module.
 */
import type { CharacterSpec } from '../src/core/character.ts';
import { centerCrossingGenome } from '../src/core/init.ts';
import { createRng } from '../src/core/random.ts';
import { cloneSettings, DEFAULT_SETTINGS, type Settings } from '../src/core/settings.ts';
import { EpisodeRunner } from '../src/sim/episode.ts';
import { controllerShape } from '../src/sim/sensors.ts';
import type { Sim } from '../src/sim/sim.ts';
import { heapBytes } from '../wasm/mujoco.ts';
import { summarise, type Summary } from './stats.ts';

/** What one character is measured on; plain data, so it crosses to a worker or a page. */
export interface Workload {
  character: string;
  /** The episode settings (the defaults for this character, episode length as asked). */
  settings: Settings;
  /** Physics steps in one pass of the fixed control sequence (the episode length). */
  steps: number;
  /** Actuators. */
  nu: number;
  /** The fixed control sequence, `steps` rows of `nu` controls, within each actuator's ctrlrange. */
  ctrl: number[];
  /** Center-crossing genomes for the episode measurements. */
  genomes: number[][];
}

export interface MeasureOptions {
  /** Timed repetitions of each measurement, after the warm-up. */
  reps: number;
  /** Passes of the fixed control sequence per bare repetition. */
  bareRunsPerRep: number;
  /** Seconds of untimed stepping and episodes before timing starts (WebAssembly tier-up). */
  warmupSeconds: number;
}

export interface CharacterMeasure {
  character: string;
  timestep: number;
  /** Bare stepping of the fixed control sequence: write ctrl, mj_step. */
  bare: { stepsPerSecond: Summary; usPerStep: number; stepsPerRep: number; finalQpos: number[] };
  /** Episodes with the default settings: a fall ends them after the grace period. */
  episodes: { episodesPerSecond: Summary; stepsPerSecond: Summary; meanSteps: number; fell: number; count: number };
  /** Episodes that run their full length (fall grace = episode length): like-for-like with bare. */
  full: { episodesPerSecond: Summary; stepsPerSecond: Summary; usPerStep: number; meanSteps: number; count: number };
  /** Bare stepping of the very controls the full episodes produced (the same physics, bit for bit). */
  replay: { stepsPerSecond: Summary; usPerStep: number; bitExact: boolean };
  /**
   * Controller + sensors + fitness per physics step (µs), the median over repetitions of
   * full-episode µs/step − replay µs/step (and − fixed-sequence µs/step), each pair measured together;
   * and the part of it that is the eligibility test (the CPG's free run, once per genome): the test
   * timed alone just before each episode, ÷ the episode's physics steps.
   */
  overhead: { usPerStepVsReplay: number; usPerStepVsBare: number; eligibilityUsPerStep: number };
  /** full ÷ replay steps per second, the median of the repetitions' ratios: the issue's "full-episode throughput ÷ bare stepping". */
  fullOverBare: number;
  fullOverBareRange: Summary;
  /** Each repetition's steps/s, in order (to pair with measurements taken between them). */
  perRep: { bare: number[]; full: number[]; replay: number[] };
  /** This thread's WebAssembly heap after the runs (bytes). */
  wasmHeapBytes: number;
}

/** The controls the full-length episodes wrote, one sequence per genome (for the native run). */
export interface RecordedControls {
  steps: number[];
  ctrl: Float64Array[];
}

/** Builds the workload of a character: a smooth, seeded control sequence and center-crossing genomes. */
export function makeWorkload(sim: Sim, spec: CharacterSpec, opts: { seconds: number; genomes: number; seed?: number }): Workload {
  const settings = cloneSettings(DEFAULT_SETTINGS);
  settings.character = spec.id;
  settings.episode.seconds = opts.seconds;
  const steps = Math.round(opts.seconds / sim.timestep);
  const range = sim.model.actuator_ctrlrange as Float64Array;
  const nu = range.length / 2;
  const rng = createRng(opts.seed ?? 1).fork(`bench-ctrl-${spec.id}`);
  // Two sines per actuator (0.4–2 Hz, random phases): gait-like, within ctrlrange.
  const waves = Array.from({ length: nu }, () => ({
    f1: rng.uniform(0.4, 2), f2: rng.uniform(0.4, 2), p1: rng.uniform(0, 2 * Math.PI), p2: rng.uniform(0, 2 * Math.PI),
  }));
  const ctrl = new Array<number>(steps * nu);
  for (let i = 0; i < steps; i++) {
    const t = i * sim.timestep;
    for (let k = 0; k < nu; k++) {
      const { f1, f2, p1, p2 } = waves[k];
      const u = 0.6 * Math.sin(2 * Math.PI * f1 * t + p1) + 0.4 * Math.sin(2 * Math.PI * f2 * t + p2);
      const lo = range[2 * k];
      const hi = range[2 * k + 1];
      ctrl[i * nu + k] = lo + (hi - lo) * (0.5 + 0.45 * u);
    }
  }
  const shape = controllerShape(spec, settings.controller);
  const grng = createRng(opts.seed ?? 1).fork(`bench-genomes-${spec.id}`);
  const genomes = Array.from({ length: opts.genomes }, () => Array.from(centerCrossingGenome(shape, grng, { targetPeriod: settings.controller.cpgPeriod })));
  return { character: spec.id, settings, steps, nu, ctrl, genomes };
}

/** Settings under which no fall ends an episode early (only an instability can). */
export function fullLengthSettings(settings: Settings): Settings {
  const s = cloneSettings(settings);
  s.episode.fallGrace = s.episode.seconds;
  return s;
}

/** One pass of a control sequence from the initial state: write ctrl, mj_step. Returns the steps. */
export function stepSequence(sim: Sim, ctrl: ArrayLike<number>, steps: number, nu: number): number {
  sim.reset();
  const c = sim.views.ctrl;
  for (let i = 0; i < steps; i++) {
    const row = i * nu;
    for (let k = 0; k < nu; k++) c[k] = ctrl[row + k];
    sim.step();
  }
  return steps;
}

/** Runs full-length episodes once, untimed, recording the controls of every step. */
export function recordControls(sim: Sim, spec: CharacterSpec, w: Workload): RecordedControls & { finalQpos: Float64Array[] } {
  const runner = new EpisodeRunner(sim, spec, fullLengthSettings(w.settings));
  const out: RecordedControls & { finalQpos: Float64Array[] } = { steps: [], ctrl: [], finalQpos: [] };
  for (const genome of w.genomes) {
    const buf = new Float64Array(w.steps * w.nu);
    let i = 0;
    const { terms } = runner.run(genome, (s) => {
      buf.set(s.views.ctrl, i * w.nu);
      i++;
    });
    out.steps.push(terms.physicsSteps);
    out.ctrl.push(buf.subarray(0, terms.physicsSteps * w.nu));
    out.finalQpos.push(Float64Array.from(sim.views.qpos));
  }
  return out;
}

/**
 * Measures one character on one thread. `onProgress` hears a line per phase; `afterRep`, if
 * given, runs after each repetition (untimed), e.g. the native run of the same repetition.
 */
export function measureCharacter(
  sim: Sim,
  spec: CharacterSpec,
  w: Workload,
  o: MeasureOptions,
  onProgress?: (line: string) => void,
  afterRep?: (rep: number, recorded: RecordedControls) => void,
): { measure: CharacterMeasure; recorded: RecordedControls } {
  const now = () => performance.now();
  const episodeRunner = new EpisodeRunner(sim, spec, w.settings);
  const fullRunner = new EpisodeRunner(sim, spec, fullLengthSettings(w.settings));
  const genomes = w.genomes.map((g) => Float32Array.from(g));

  onProgress?.(`${spec.id}: recording the controls of ${genomes.length} full-length episodes`);
  const recorded = recordControls(sim, spec, w);
  // A bare replay of recorded controls must land on the episode's final state exactly.
  let bitExact = true;
  recorded.ctrl.forEach((ctrl, g) => {
    stepSequence(sim, ctrl, recorded.steps[g], w.nu);
    const q = sim.views.qpos;
    const want = recorded.finalQpos[g];
    for (let i = 0; i < q.length; i++) if (!Object.is(q[i], want[i])) bitExact = false;
  });

  onProgress?.(`${spec.id}: warm-up ${o.warmupSeconds} s`);
  const warmEnd = now() + o.warmupSeconds * 1000;
  let g = 0;
  do {
    stepSequence(sim, w.ctrl, w.steps, w.nu);
    fullRunner.run(genomes[g++ % genomes.length]);
    episodeRunner.run(genomes[g++ % genomes.length]);
  } while (now() < warmEnd);

  const bareRates: number[] = [];
  const fullRates: number[] = [];
  const fullEpisodeRates: number[] = [];
  const replayRates: number[] = [];
  const episodeRates: number[] = [];
  const episodeStepRates: number[] = [];
  let bareFinal: number[] = [];
  let fullSteps = 0;
  let episodeSteps = 0;
  let fell = 0;
  const pairedRatios: number[] = [];
  const pairedOverheads: number[] = [];
  const bareOverheads: number[] = [];
  const eligibilityCosts: number[] = [];
  // Interleaved finely (a bare pass, a full episode, its replay, the next…), so that a shared
  // machine's load hits the measurements that are compared alike.
  for (let r = 0; r < o.reps; r++) {
    onProgress?.(`${spec.id}: repetition ${r + 1}/${o.reps}`);
    let bareT = 0;
    let bareSteps = 0;
    let fullT = 0;
    let fullN = 0;
    let replayT = 0;
    let replayN = 0;
    let eligibilityT = 0;
    const passes = Math.max(o.bareRunsPerRep, genomes.length);
    for (let k = 0; k < passes; k++) {
      if (k < o.bareRunsPerRep) {
        const t = now();
        bareSteps += stepSequence(sim, w.ctrl, w.steps, w.nu);
        bareT += now() - t;
        if (k === 0) bareFinal = Array.from(sim.views.qpos);
      }
      if (k < genomes.length) {
        // The eligibility test timed alone, as the episode runs it: a block before its first step.
        let t = now();
        fullRunner.passesEligibility(genomes[k]);
        eligibilityT += now() - t;
        t = now();
        fullN += fullRunner.run(genomes[k]).terms.physicsSteps;
        fullT += now() - t;
        t = now();
        replayN += stepSequence(sim, recorded.ctrl[k], recorded.steps[k], w.nu);
        replayT += now() - t;
      }
    }
    bareRates.push(bareSteps / (bareT / 1000));
    fullRates.push(fullN / (fullT / 1000));
    fullEpisodeRates.push(genomes.length / (fullT / 1000));
    replayRates.push(replayN / (replayT / 1000));
    pairedRatios.push(replayT / replayN / (fullT / fullN));
    pairedOverheads.push((1000 * fullT) / fullN - (1000 * replayT) / replayN);
    bareOverheads.push((1000 * fullT) / fullN - (1000 * bareT) / bareSteps);
    eligibilityCosts.push((1000 * eligibilityT) / fullN);
    fullSteps = fullN;

    const t = now();
    let steps = 0;
    fell = 0;
    for (const genome of genomes) {
      const { terms } = episodeRunner.run(genome);
      steps += terms.physicsSteps;
      if (terms.fell) fell++;
    }
    const sec = (now() - t) / 1000;
    episodeRates.push(genomes.length / sec);
    episodeStepRates.push(steps / sec);
    episodeSteps = steps;
    afterRep?.(r, recorded);
  }

  const bare = summarise(bareRates);
  const full = summarise(fullRates);
  const replay = summarise(replayRates);
  const us = (rate: number) => 1e6 / rate;
  const measure: CharacterMeasure = {
    character: spec.id,
    timestep: sim.timestep,
    bare: { stepsPerSecond: bare, usPerStep: us(bare.median), stepsPerRep: o.bareRunsPerRep * w.steps, finalQpos: bareFinal },
    episodes: {
      episodesPerSecond: summarise(episodeRates),
      stepsPerSecond: summarise(episodeStepRates),
      meanSteps: episodeSteps / genomes.length,
      fell,
      count: genomes.length,
    },
    full: { episodesPerSecond: summarise(fullEpisodeRates), stepsPerSecond: full, usPerStep: us(full.median), meanSteps: fullSteps / genomes.length, count: genomes.length },
    replay: { stepsPerSecond: replay, usPerStep: us(replay.median), bitExact },
    overhead: {
      usPerStepVsReplay: summarise(pairedOverheads).median,
      usPerStepVsBare: summarise(bareOverheads).median,
      eligibilityUsPerStep: summarise(eligibilityCosts).median,
    },
    fullOverBare: summarise(pairedRatios).median,
    fullOverBareRange: summarise(pairedRatios),
    perRep: { bare: bareRates, full: fullRates, replay: replayRates },
    wasmHeapBytes: heapBytes(sim.data),
  };
  return { measure, recorded: { steps: recorded.steps, ctrl: recorded.ctrl } };
}
