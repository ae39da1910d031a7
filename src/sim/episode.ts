/**
 * One episode: the controller drives a character from its initial pose for the episode's
 * length (or until a fall's grace period or an instability ends it) while the fitness
 * accumulates. An episode is a pure function of (genome, settings): same inputs, same terms,
 * bit for bit, in any thread.
 *
 * `Episode` steps it one physics step at a time (the page's real-time replay); `run` is that
 * loop to the end, so evaluation and replay share one implementation.
 */
import type { CharacterSpec } from '../core/character.ts';
import { FitnessAccumulator, emptyTerms, score, type FitnessTerms } from '../core/fitness.ts';
import { Network, measureOscillation, type NetworkShape } from '../core/network.ts';
import { createRng } from '../core/random.ts';
import type { Settings } from '../core/settings.ts';
import { gaitPushes, perturbedStart } from './perturb.ts';
import { controllerShape, floorContact, GRAVITY, mapSensors, mirroredJointInputs, readInputs, turnValue, writeControls, writeStance, type SensorMap } from './sensors.ts';
import type { Sim } from './sim.ts';

const TRIAL_SEED = 0x7e57;

/**
 * How often (in physics steps) MuJoCo's warning counters are read during an episode, besides
 * once at its end. A read costs 16–27 µs (eight embind handles), as much as 30–60 controller
 * steps. A warning makes the score 0 whenever it is seen, so the reads in between only save
 * the simulation of a broken episode's rest: once per 10 s at the 10 ms step.
 */
const WARNING_CHECK_INTERVAL = 1000;

/**
 * The guard against a vibrating controller: an episode whose actuator targets reverse direction
 * more often than this, per actuator and second on average, is refused like an unstable one
 * (score 0). Gaits at 1–4 Hz reverse a few times a second (≤ 16 in every evolved gait so far);
 * a quadruped with reflexes found 34, a bang-bang chatter at a 10 ms step is near 50.
 */
export const MAX_CONTROL_REVERSALS = 25;

export interface EpisodeResult {
  terms: FitnessTerms;
  fitness: number;
  /** Physics steps simulated for it: the nominal episode's, and in an evaluation every trial's. */
  steps: number;
}

/**
 * A disturbed start (the robustness test of a gait): offsets added to the actuated joints'
 * initial positions, in actuator order (rad or m), and a push — an initial velocity (m/s, world
 * frame) given to the root body. Applied after the reset, before the first step.
 */
export interface StartPerturbation {
  jointOffsets?: ArrayLike<number>;
  push?: readonly [number, number, number];
  /** Pushes during the episode (training only), in increasing order of step. */
  gaitPushes?: readonly GaitPush[];
  /**
   * A helping hand (paper §5): a constant upward force on the head, as a fraction of the body
   * weight, for the whole episode — as one holds a child learning to walk.
   */
  assist?: number;
  /**
   * Seconds the CPG runs ahead before the first physics step, on the standing body's sensors
   * (training only): the gait begins at another phase of its rhythm.
   */
  cpgLead?: number;
}

/** A push during an episode: `velocity` (m/s, world frame) added to the root's just before physics step `step` (0-based). */
export interface GaitPush {
  step: number;
  velocity: readonly [number, number, number];
}

/**
 * A series of disturbed starts: 0 the fixed one, n > 0 the n-th drawn afresh, 'validation' the
 * held-out one of a run's final pick.
 */
export type TrialSeries = number | 'validation';

/** Called after each physics step of a recorded episode (replays, trajectories, plots). */
export type StepObserver = (sim: Sim, network: Network, inputs: Float64Array) => void;

/**
 * Runs episodes of one character on one Sim, reusing its MjData. Resolve once, run many.
 */
export class EpisodeRunner {
  readonly map: SensorMap;
  readonly shape: NetworkShape;
  /** The inputs of each mirrored pair of joint angles, for the fitness's posture offset. */
  readonly mirroredJoints: Int32Array;
  /** Physics steps an episode lasts unless it ends early. */
  readonly episodeSteps: number;
  /** The disturbed starts of trials 2, 3, … (series 0): fixed, so every genome meets the same ones. */
  readonly trialStarts: readonly StartPerturbation[];
  /** The series the latest evaluation used, and its starts. */
  private series: { index: TrialSeries; starts: readonly StartPerturbation[] };

  constructor(
    readonly sim: Sim,
    readonly spec: CharacterSpec,
    readonly settings: Settings,
  ) {
    this.map = mapSensors(sim, spec, settings.controller.tiltGain, settings.controller.turnInput ? turnValue(settings.fitness.command) : undefined);
    this.shape = controllerShape(spec, settings.controller);
    this.mirroredJoints = mirroredJointInputs(spec, settings.fitness.symmetry);
    this.episodeSteps = Math.round(settings.episode.seconds / sim.timestep);
    this.trialStarts = this.trialStartsOf(0);
    this.series = { index: 0, starts: this.trialStarts };
  }

  /**
   * The disturbed starts of series `index`: 0 is the fixed one; numbers > 0 are drawn afresh
   * (a run may draw a new series every generation, so a gait cannot fit a few fixed pushes);
   * 'validation' is held out from training, for a run's final pick.
   */
  trialStartsOf(index: TrialSeries): readonly StartPerturbation[] {
    // None is the assessment's series: a gait is tested on starts it was not trained on.
    const trials = createRng(TRIAL_SEED);
    const base = trials.fork('training');
    const rng = index === 'validation' ? trials.fork('validation') : index === 0 ? base : base.fork(`series ${index}`);
    // Training's shoves may be harder than the test's, and go on during the gait; the
    // validation's are the test's.
    const { trials: count, trialScale, trialPushes, trialPairs, trialCpgLead } = this.settings.evolution;
    const validation = index === 'validation';
    const scale = validation ? 1 : trialScale;
    const pushes = validation ? 0 : trialPushes;
    const lead = validation ? 0 : trialCpgLead;
    const starts: StartPerturbation[] = [];
    for (let i = 0; i < count - 1; i++) {
      if (trialPairs && !validation && i % 2 === 1) {
        starts.push(mirrored(starts[i - 1]));
        continue;
      }
      const start = perturbedStart(this.map, rng.fork(i), scale);
      // Streams of their own: the start stays what it is without them.
      if (pushes > 0) start.gaitPushes = gaitPushes(rng.fork(`gait pushes ${i}`), pushes, this.episodeSteps, scale);
      if (lead > 0) start.cpgLead = lead * rng.fork(`cpg lead ${i}`).next();
      starts.push(start);
    }
    return starts;
  }

  /**
   * The fitness of a genome: the mean (or, with trial-score 'worst', the least) over its trials
   * (one, the nominal episode, by default) from the disturbed starts of series `trialSeries`;
   * the terms are those of the nominal episode. `nominalTerms`: that episode's terms, known from an
   * earlier run of it under these settings and this assist; it is then not simulated again.
   */
  evaluate(genome: ArrayLike<number>, assist = 0, trialSeries: TrialSeries = 0, nominalTerms?: FitnessTerms): EpisodeResult {
    const nominal = nominalTerms ? { terms: nominalTerms, fitness: score(nominalTerms, this.settings.fitness), steps: 0 } : this.run(genome, undefined, assist ? { assist } : undefined);
    if (this.trialStarts.length === 0 || nominal.terms.ineligible) return nominal;
    if (this.series.index !== trialSeries) this.series = { index: trialSeries, starts: this.trialStartsOf(trialSeries) };
    const worst = this.settings.evolution.trialScore === 'worst';
    let sum = nominal.fitness;
    let least = nominal.fitness;
    let steps = nominal.steps;
    // The nominal episode passed the eligibility test: the CPG is the same in every trial.
    for (const start of this.series.starts) {
      const trial = this.run(genome, undefined, assist ? { ...start, assist } : start, true);
      sum += trial.fitness;
      least = Math.min(least, trial.fitness);
      steps += trial.steps;
    }
    return { terms: nominal.terms, fitness: worst ? least : sum / (this.series.starts.length + 1), steps };
  }

  /** One episode to its end; `eligible`: the genome is known to pass the eligibility test. */
  run(genome: ArrayLike<number>, observe?: StepObserver, perturbation?: StartPerturbation, eligible = false): EpisodeResult {
    const episode = new Episode(this, genome, perturbation, eligible);
    while (!episode.done) {
      episode.step();
      observe?.(this.sim, episode.network, episode.inputs);
    }
    return episode.result();
  }

  /**
   * The eligibility test: the CPG, run alone, oscillates (`measureOscillation`). True too where
   * no test applies (it is off, or there is no CPG). An episode runs it before its first step;
   * it moves no physics.
   */
  passesEligibility(genome: ArrayLike<number>): boolean {
    if (!this.settings.controller.eligibility || this.shape.neurons === 0) return true;
    return measureOscillation(this.shape, genome, { dt: this.sim.timestep }).oscillates;
  }

  /**
   * Starts an episode to be advanced by `step()`. It resets the runner's Sim: one episode at a
   * time per runner, and the previous one is void.
   */
  start(genome: ArrayLike<number>, perturbation?: StartPerturbation): Episode {
    return new Episode(this, genome, perturbation);
  }
}

/** An episode in progress. `result()` once `done`, before the Sim is used for anything else. */
export class Episode {
  readonly network: Network;
  /** The network inputs after the latest step. */
  readonly inputs: Float64Array;
  /** Foot contact forces after the latest step, as fractions of the body weight. */
  readonly footForces: Float64Array;
  /** Head position at the start (m): where the target starts. */
  readonly headStart = new Float64Array(3);
  /** Physics steps the episode lasts unless it ends early. */
  readonly maxSteps: number;
  /** Physics steps taken. */
  stepsTaken = 0;
  done = false;

  private readonly runner: EpisodeRunner;
  /** Set once the episode is simulated (an ineligible genome never is). */
  private readonly fitness: FitnessAccumulator | undefined;
  private readonly graceSteps: number;
  private readonly sample = { hx: 0, hy: 0, hz: 0, sumSqAcc: 0, fallen: false, floorContact: false };
  private fallStep = -1;
  private unstable = '';
  /** The step after which the warning counters were last read, and the next (a compare, not a %, every step). */
  private warningsReadAt = -1;
  private nextWarningRead = WARNING_CHECK_INTERVAL;
  /** Direction (−1, 0, 1) of each actuator target's latest change, and the reversals so far. */
  private readonly ctrlDirection: Int8Array;
  private ctrlReversals = 0;
  /** The network's reflexes switch on foot contact: its stance flags are set before each step. */
  private readonly gated: boolean;
  private readonly pushes: readonly GaitPush[];
  /** Index into `pushes` of the next push, and its step (−1: none left). */
  private nextPush = 0;
  private nextPushStep = -1;
  private final: EpisodeResult | undefined;

  /** `eligible`: the genome is known to pass the eligibility test (another trial of it did). */
  constructor(runner: EpisodeRunner, genome: ArrayLike<number>, perturbation?: StartPerturbation, eligible = false) {
    const { settings, sim, map, shape } = runner;
    this.runner = runner;
    this.network = new Network(shape, genome);
    // Told to turn right, a mirrored controller starts as the mirror image of one told to turn
    // left. An untied one starts at the swap's image too, as it has since the turn input came.
    if (map.turn < 0) this.network.reset(settings.controller.mirror === 'antiphase' ? 'antiphase' : 'swap');
    this.inputs = new Float64Array(map.inputs);
    this.footForces = new Float64Array(map.touchAdr.length);
    this.ctrlDirection = new Int8Array(map.outputs);
    this.gated = shape.reflexGate === true;
    this.maxSteps = runner.episodeSteps;
    this.pushes = checkedPushes(map, perturbation?.gaitPushes);
    this.nextPushStep = this.pushes.length > 0 ? this.pushes[0].step : -1;
    this.graceSteps = Math.round(settings.episode.fallGrace / sim.timestep);
    if (!eligible && !runner.passesEligibility(genome)) {
      // Never simulated: the Sim is left as it was.
      const terms = emptyTerms({ ineligible: true });
      this.final = { terms, fitness: score(terms, settings.fitness), steps: 0 };
      this.done = true;
      return;
    }
    sim.reset();
    if (perturbation) perturb(sim, map, perturbation);
    const { xpos } = sim.views;
    const head = 3 * map.headBody;
    this.fitness = new FitnessAccumulator(settings.fitness, this.footForces.length, runner.mirroredJoints);
    readInputs(sim, map, this.inputs, this.footForces);
    this.fitness.begin(xpos[head], xpos[head + 1], xpos[head + 2], this.footForces);
    this.headStart.set(xpos.subarray(head, head + 3));
    if (perturbation?.cpgLead !== undefined) this.leadCpg(perturbation.cpgLead);
    if (this.maxSteps <= 0) this.done = true;
  }

  /** Simulated seconds since the start. */
  get time(): number {
    return this.stepsTaken * this.runner.sim.timestep;
  }

  /** Reversals of the actuator targets' direction so far, per actuator and simulated second. */
  get reversalRate(): number {
    return this.stepsTaken > 0 ? this.ctrlReversals / this.runner.map.outputs / this.time : 0;
  }

  /** Advances one physics step; does nothing once `done`. */
  step(): void {
    if (this.done || !this.fitness) return;
    const { sim, map, spec } = this.runner;
    const { qpos, qvel, ctrl } = sim.views;
    const { inputs, footForces, sample } = this;
    const dt = sim.timestep;
    const step = this.stepsTaken;

    if (this.gated) writeStance(map, footForces, this.runner.settings.fitness.contactThreshold, this.network.stance);
    this.ctrlReversals += writeControls(map, this.network.step(inputs, dt), ctrl, this.ctrlDirection);
    if (step === this.nextPushStep) this.push(qvel);
    sim.step();

    let unstable = instability(qpos, qvel, spec.maxJointSpeed);
    if (step + 1 === this.nextWarningRead) {
      this.nextWarningRead += WARNING_CHECK_INTERVAL;
      if (!unstable) {
        unstable = warningText(sim);
        this.warningsReadAt = step + 1;
      }
    }
    this.unstable = unstable;
    readInputs(sim, map, inputs, footForces);
    // Read after the warning check, which may have grown the heap (the views are then new).
    const { qacc, xpos } = sim.views;
    // Equation (2)'s "all accelerations a of the joints", as the paper has it: the actuated
    // joints' accelerations added as they are, so a slide (the monoped's piston, m/s²) sums
    // with hinges (rad/s²).
    let sumSq = 0;
    for (let k = 0; k < map.outputs; k++) {
      const a = qacc[map.actuatedDof[k]];
      sumSq += a * a;
    }
    const head = 3 * map.headBody;
    sample.hx = xpos[head];
    sample.hy = xpos[head + 1];
    sample.hz = xpos[head + 2];
    sample.sumSqAcc = sumSq;
    sample.fallen = sample.hz < spec.fallHeight;
    sample.floorContact = floorContact(sim, map);
    const penalty = sample.fallen || sample.floorContact || unstable !== '';
    this.fitness.addStep(dt, sample, footForces, penalty, inputs);

    this.stepsTaken = step + 1;
    if (sample.fallen && this.fallStep < 0) this.fallStep = step;
    if (unstable || (this.fallStep >= 0 && step - this.fallStep >= this.graceSteps) || this.stepsTaken >= this.maxSteps) this.done = true;
  }

  /** Runs the CPG `seconds` ahead on the sensors of the body as it stands; the body does not move. */
  private leadCpg(seconds: number): void {
    if (!Number.isFinite(seconds) || seconds < 0) throw new Error(`a CPG lead must be a time ≥ 0 s, got ${seconds}`);
    const { sim, map, settings } = this.runner;
    if (this.gated) writeStance(map, this.footForces, settings.fitness.contactThreshold, this.network.stance);
    const steps = Math.round(seconds / sim.timestep);
    for (let i = 0; i < steps; i++) this.network.step(this.inputs, sim.timestep);
  }

  /** Applies the push due now and finds the next. */
  private push(qvel: Float64Array): void {
    pushRoot(this.runner.map, qvel, this.pushes[this.nextPush++].velocity);
    this.nextPushStep = this.nextPush < this.pushes.length ? this.pushes[this.nextPush].step : -1;
  }

  /** The terms so far, as if the episode ended now (for a live display); the episode goes on unchanged. */
  liveTerms(): FitnessTerms {
    if (this.final || !this.fitness) return this.result().terms;
    const head = 3 * this.runner.map.headBody;
    const xpos = this.runner.sim.views.xpos;
    const terms = this.fitness.finish(xpos[head], xpos[head + 1], xpos[head + 2]);
    terms.unstable = this.unstable;
    return terms;
  }

  /** The episode's terms and fitness; call once `done` (earlier, it ends the episode where it stands). */
  result(): EpisodeResult {
    if (this.final) return this.final;
    this.done = true;
    const { sim, map, settings } = this.runner;
    let unstable = this.unstable;
    if (!unstable && this.warningsReadAt !== this.stepsTaken) unstable = warningText(sim);
    const reversalRate = this.reversalRate;
    if (!unstable && reversalRate > MAX_CONTROL_REVERSALS) unstable = `vibration: the actuator targets reversed ${reversalRate.toFixed(0)} times a second`;
    const head = 3 * map.headBody;
    const xpos = sim.views.xpos;
    const terms = this.fitness!.finish(xpos[head], xpos[head + 1], xpos[head + 2]);
    terms.unstable = unstable;
    this.final = { terms, fitness: score(terms, settings.fitness), steps: this.stepsTaken };
    return this.final;
  }
}

/** The same start with every push reversed: the other half of a mirrored pair of trials. */
function mirrored(start: StartPerturbation): StartPerturbation {
  const reversed = (v: readonly [number, number, number]) => [-v[0], -v[1], -v[2]] as const;
  return {
    ...start,
    ...(start.push ? { push: reversed(start.push) } : {}),
    ...(start.gaitPushes ? { gaitPushes: start.gaitPushes.map((p) => ({ step: p.step, velocity: reversed(p.velocity) })) } : {}),
  };
}

function perturb(sim: Sim, map: SensorMap, { jointOffsets, push, assist }: StartPerturbation): void {
  const { qpos, qvel } = sim.views;
  // mj_resetData zeroes xfrc_applied and mj_step leaves it alone: set once, it holds all episode.
  if (assist) sim.data.xfrc_applied[6 * map.headBody + 2] = assist * map.totalMass * GRAVITY;
  if (jointOffsets) {
    if (jointOffsets.length !== map.outputs) throw new Error(`a start perturbation needs ${map.outputs} joint offsets, got ${jointOffsets.length}`);
    for (let k = 0; k < map.outputs; k++) qpos[map.actuatedQpos[k]] += jointOffsets[k];
  }
  if (push) pushRoot(map, qvel, push);
  sim.forward();
}

/** The root free joint's linear-velocity address; throws for a model without one. */
function rootDof(map: SensorMap): number {
  if (map.rootDof < 0) throw new Error('a push needs a free root joint');
  return map.rootDof;
}

/** Adds `velocity` (m/s, world frame) to the root's: the whole body is shoved at once. */
function pushRoot(map: SensorMap, qvel: Float64Array, velocity: readonly number[]): void {
  const dof = rootDof(map);
  for (let i = 0; i < 3; i++) qvel[dof + i] += velocity[i];
}

function checkedPushes(map: SensorMap, pushes: readonly GaitPush[] | undefined): readonly GaitPush[] {
  if (!pushes || pushes.length === 0) return [];
  rootDof(map); // refused before the episode, not at its first push
  pushes.forEach(({ step }, k) => {
    if (!Number.isInteger(step) || step < 0 || (k > 0 && step <= pushes[k - 1].step)) throw new Error(`gait push ${k}: its step must be an integer ≥ 0, after the previous push's, got ${step}`);
  });
  return pushes;
}

/** A reason when the state is not finite or a dof moves implausibly fast, else ''. */
function instability(qpos: Float64Array, qvel: Float64Array, maxSpeed: number): string {
  // Every step, so first a branch-free test (x · 0 is NaN for ±∞ and NaN; max propagates NaN),
  // then, only when it fails, the loops that name the reason.
  let zero = 0;
  for (let i = 0; i < qpos.length; i++) zero += qpos[i] * 0;
  let fastest = 0;
  for (let i = 0; i < qvel.length; i++) fastest = Math.max(fastest, Math.abs(qvel[i]));
  if (zero === 0 && fastest <= maxSpeed) return '';
  for (let i = 0; i < qpos.length; i++) if (!Number.isFinite(qpos[i])) return 'non-finite position';
  for (let i = 0; i < qvel.length; i++) {
    const v = qvel[i];
    if (!(v <= maxSpeed && v >= -maxSpeed)) return Number.isFinite(v) ? `speed ${Math.abs(v).toFixed(1)} beyond ${maxSpeed}` : 'non-finite velocity';
  }
  return '';
}

function warningText(sim: Sim): string {
  const w = sim.warnings();
  const names = Object.keys(w);
  return names.length ? `MuJoCo warning ${names.map((n) => `${n} ×${w[n]}`).join(', ')}` : '';
}
