/**
 * The fitness of paper §4.2, equations (1)–(5), accumulated step by step from plain numbers,
 * so it knows nothing of MuJoCo and can be tested on hand-made trajectories.
 *
 *   d(t) = Δt / (1 + max(0, |x_h − x_t| − r))        (1), made finite inside the radius (DESIGN.md)
 *   e(t) = ln(1 + Σ_J a_J²)                            (2)
 *   p(t) = 0 in a penalty state, else 1                (3)
 *   Z(t) = d p / (1 + η e)                             (4)
 *   Z    = min(s, s_max) · Σ Z(t)                      (5), step factor off for "stand still"
 *
 * Beyond the paper, a character with left–right pairs of joints may be scored on the symmetry
 * of its posture (`symmetry`, 0 = off): Z / (1 + w · P), where P is the mean over the pairs of
 * |the left joint's mean angle − the right one's| over the episode, in the network's units
 * (±1 spans a joint's range). A biped that limps holds its legs 0.4–0.5 apart there; the
 * robust gaits so far, below 0.01 (EXPERIMENTS.md, "Session 31"). Weighted from the start, it
 * made a limping seed step on the spot; from generation 80, that seed went on limping; and the
 * symmetric gaits it gave were no more robust ("Session 32").
 *
 * Departures that the measured pitfalls forced, each with the paper's version as an option:
 * a step is a debounced touchdown (raw contact flickers tens of times a second), and with
 * several feet one counts only after another foot's (a biped hopping on one foot makes one
 * step; the paper's rule, `stepRule: 'paper'`, counts every change of the number of feet on the
 * ground, so about two per footfall, and s_max binds sooner), and a fall — or any non-foot body on the floor — scales the score by `fallFactor`
 * (otherwise a dive after earning the step factor outranks a walker that never fell, and a
 * quadruped that rests a knee on the floor now and then loses only those instants).
 */
import * as dm from './detmath.ts';

export type Command = 'forward' | 'left' | 'right' | 'still';
export const COMMANDS: readonly Command[] = ['forward', 'left', 'right', 'still'];

export type StepRule = 'debounced' | 'paper';
/** 'paper': equation (5). 'distance': the distance travelled along the target, nothing else (the paper's first, cheated attempt). */
export type Objective = 'paper' | 'distance';
export const OBJECTIVES: readonly Objective[] = ['paper', 'distance'];

export interface FitnessSettings {
  command: Command;
  /** Target speed v (m/s). */
  speed: number;
  /** Radius r around the target within which d is maximal (m). */
  radius: number;
  /** η, the weight of the energy term. */
  eta: number;
  /** s_max, the cap on counted steps. */
  maxSteps: number;
  /** Radius of the arc followed by "turn left" and "turn right" (m). */
  turnRadius: number;
  stepRule: StepRule;
  /** With 'debounced': a contact state counts once it has lasted this long (s). */
  minContactTime: number;
  /** A foot touches the ground when its contact force exceeds this fraction of the body weight. */
  contactThreshold: number;
  /** Score multiplier for an episode that fell or put a non-foot body on the floor (1 = the paper: no extra cost). */
  fallFactor: number;
  objective: Objective;
  /** w: the score is divided by 1 + w · the posture offset P between mirrored joints (0 = the paper). */
  symmetry: number;
}

export const DEFAULT_FITNESS: FitnessSettings = {
  command: 'forward',
  speed: 0.5,
  radius: 0.3,
  eta: 0.01,
  maxSteps: 20,
  turnRadius: 2,
  stepRule: 'debounced',
  minContactTime: 0.1,
  contactThreshold: 0.05,
  fallFactor: 0.5,
  objective: 'paper',
  symmetry: 0,
};

/** Target head position at time t for a start at (x0, y0, z0), walking along +x. */
export function targetAt(s: Pick<FitnessSettings, 'command' | 'speed' | 'turnRadius'>, t: number, x0: number, y0: number, z0: number, out: Float64Array): Float64Array {
  const travelled = s.speed * t;
  out[2] = z0;
  switch (s.command) {
    case 'still':
      out[0] = x0;
      out[1] = y0;
      break;
    case 'forward':
      out[0] = x0 + travelled;
      out[1] = y0;
      break;
    case 'left':
    case 'right': {
      // An arc of radius R that starts heading +x and curves toward +y (left) or −y (right).
      const side = s.command === 'left' ? 1 : -1;
      const phi = travelled / s.turnRadius;
      out[0] = x0 + s.turnRadius * dm.sin(phi);
      out[1] = y0 + side * s.turnRadius * (1 - dm.cos(phi));
      break;
    }
  }
  return out;
}

/** Everything an episode measured; `score` turns it into one number. */
export interface FitnessTerms {
  /** Σ Z(t) of equation (4). */
  sumZ: number;
  /** Σ d(t): time-weighted closeness to the target (s). */
  sumD: number;
  /** Σ e(t) over steps. */
  sumE: number;
  /** Seconds spent in a penalty state. */
  penaltyTime: number;
  /** Steps counted by the active rule, before the cap. */
  steps: number;
  /** Head displacement along the target path (m): Δx forward, arc length when turning. */
  distance: number;
  /** |heading of the head's path − heading of the target| at the end (degrees). */
  headingError: number;
  /** Distance of the head from the target at the end (m). */
  finalError: number;
  fell: boolean;
  /** Instability seen (non-finite state, implausible speed, MuJoCo warning); empty if none. */
  unstable: string;
  /** A body other than a foot touched the floor at some point. */
  floorContact: boolean;
  /** Simulated seconds. */
  duration: number;
  /** Physics steps simulated. */
  physicsSteps: number;
  /** Mean time between counted steps of one foot (s), NaN when fewer than two. */
  stepPeriod: number;
  /** The genome's CPG did not oscillate and it was never simulated. */
  ineligible: boolean;
  /** P: the mean over the mirrored pairs of joints of |left's mean angle − right's|, in the network's units (0 without pairs). */
  postureOffset: number;
}

export type ScoreWeights = Pick<FitnessSettings, 'command' | 'maxSteps' | 'fallFactor'> & Partial<Pick<FitnessSettings, 'objective' | 'symmetry'>>;

/** Equation (5), from the terms alone, so s_max and the fall cost can change without re-simulating. */
export function score(terms: FitnessTerms, w: ScoreWeights): number {
  if (terms.ineligible || terms.unstable) return 0;
  if (w.objective === 'distance') return Number.isFinite(terms.distance) ? terms.distance : 0;
  const stepFactor = w.command === 'still' ? 1 : Math.min(terms.steps, w.maxSteps);
  const fall = terms.fell || terms.floorContact ? w.fallFactor : 1;
  const symmetric = w.symmetry ? 1 / (1 + w.symmetry * terms.postureOffset) : 1;
  const z = stepFactor * terms.sumZ * fall * symmetric;
  return Number.isFinite(z) ? z : 0;
}

/** The terms of an episode that never ran (an ineligible genome, a failed evaluation). */
export function emptyTerms(overrides: Partial<FitnessTerms> = {}): FitnessTerms {
  return {
    sumZ: 0, sumD: 0, sumE: 0, penaltyTime: 0, steps: 0, distance: 0, headingError: 0, finalError: 0,
    fell: false, unstable: '', floorContact: false, duration: 0, physicsSteps: 0, stepPeriod: NaN, ineligible: false, postureOffset: 0,
    ...overrides,
  };
}

/** What one physics step tells the fitness. Reused every step: no allocation. */
export interface StepSample {
  /** Head centre (m). */
  hx: number;
  hy: number;
  hz: number;
  /** Σ a_J² over actuated joints. */
  sumSqAcc: number;
  /** Fallen: head below the fall height. */
  fallen: boolean;
  /** A non-foot body touches the floor. */
  floorContact: boolean;
}

/**
 * Accumulates the terms over an episode. `begin` once with the start head position, then
 * `addStep` after every physics step, with the feet's contact forces as fractions of weight
 * and, for the posture offset, the joint angles (indices into them in `mirroredJoints`).
 */
export class FitnessAccumulator {
  private readonly target = new Float64Array(3);
  private readonly feetCount: number;
  private readonly footRaw: Uint8Array;
  private readonly footStable: Uint8Array;
  private readonly footSince: Float64Array;
  private readonly footLastDown: Float64Array;
  private x0 = 0;
  private y0 = 0;
  private z0 = 0;
  private t = 0;
  private lastTouchdownFoot = -1;
  private rawOnCount = -1;
  private periodSum = 0;
  private periodCount = 0;
  /** Turning: the angle swept about the arc's centre, unwrapped step by step, and its last raw value in (−π, π]. */
  private swept = 0;
  private sweptRaw = 0;
  private terms: FitnessTerms = emptyTerms();
  /** Per mirrored pair, Σ over steps of (left angle − right angle). */
  private readonly postureSums: Float64Array;

  constructor(
    private readonly settings: FitnessSettings,
    feet: number,
    /** Left, right, left, right, …: the joint angles of each mirrored pair, as indices into `addStep`'s `angles`. */
    private readonly mirroredJoints: ArrayLike<number> = [],
  ) {
    if (mirroredJoints.length % 2 !== 0) throw new Error(`mirrored joints come in pairs; got ${mirroredJoints.length} indices`);
    this.postureSums = new Float64Array(mirroredJoints.length / 2);
    this.feetCount = feet;
    this.footRaw = new Uint8Array(feet);
    this.footStable = new Uint8Array(feet);
    this.footSince = new Float64Array(feet);
    this.footLastDown = new Float64Array(feet);
  }

  begin(hx: number, hy: number, hz: number, footForces: ArrayLike<number>): void {
    this.x0 = hx;
    this.y0 = hy;
    this.z0 = hz;
    this.t = 0;
    this.terms = emptyTerms();
    this.lastTouchdownFoot = -1;
    this.periodSum = 0;
    this.periodCount = 0;
    this.swept = 0;
    this.sweptRaw = 0;
    this.postureSums.fill(0);
    let on = 0;
    for (let f = 0; f < this.feetCount; f++) {
      const c = footForces[f] > this.settings.contactThreshold ? 1 : 0;
      this.footRaw[f] = c;
      this.footStable[f] = c;
      this.footSince[f] = 0;
      this.footLastDown[f] = NaN;
      on += c;
    }
    this.rawOnCount = on;
  }

  /** Adds one step of length dt that ended at the state in `s`; `inPenalty` zeroes p(t). */
  addStep(dt: number, s: StepSample, footForces: ArrayLike<number>, inPenalty: boolean, angles?: ArrayLike<number>): void {
    const st = this.settings;
    const terms = this.terms;
    this.t += dt;
    let tx: number;
    let ty: number;
    let tz: number;
    if (st.command === 'forward') {
      // targetAt's forward case, inline: this runs every physics step.
      tx = this.x0 + st.speed * this.t;
      ty = this.y0;
      tz = this.z0;
    } else {
      targetAt(st, this.t, this.x0, this.y0, this.z0, this.target);
      if (st.command !== 'still') this.trackSwept(s.hx, s.hy);
      tx = this.target[0];
      ty = this.target[1];
      tz = this.target[2];
    }
    const dx = s.hx - tx;
    const dy = s.hy - ty;
    const dz = s.hz - tz;
    const dist = Math.sqrt(dx * dx + dy * dy + dz * dz);
    const d = dt / (1 + Math.max(0, dist - st.radius));
    const e = dm.log1p(s.sumSqAcc);
    const p = inPenalty ? 0 : 1;
    terms.sumD += d;
    terms.sumE += e;
    terms.sumZ += (d * p) / (1 + e * st.eta);
    if (inPenalty) terms.penaltyTime += dt;
    if (s.fallen) terms.fell = true;
    if (s.floorContact) terms.floorContact = true;
    terms.duration = this.t;
    terms.physicsSteps++;
    this.countSteps(footForces);
    const pairs = this.mirroredJoints;
    if (angles) for (let p = 0; p < this.postureSums.length; p++) this.postureSums[p] += angles[pairs[2 * p]] - angles[pairs[2 * p + 1]];
  }

  /** Closes the episode with the final head position and returns its terms. */
  finish(hx: number, hy: number, hz: number): FitnessTerms {
    const st = this.settings;
    const terms = this.terms;
    targetAt(st, this.t, this.x0, this.y0, this.z0, this.target);
    terms.finalError = dm.hypot3(hx - this.target[0], hy - this.target[1], hz - this.target[2]);
    const mx = hx - this.x0;
    const my = hy - this.y0;
    if (st.command === 'left' || st.command === 'right') {
      // Progress along the arc: the angle the head has swept about the arc's centre, unwrapped,
      // so that a walker turning tighter than the arc, round past its far side, is not read as
      // one that went the other way.
      this.trackSwept(hx, hy);
      const side = st.command === 'left' ? 1 : -1;
      const swept = this.swept;
      terms.distance = swept * st.turnRadius;
      // Off the arc: the displacement against the chord to the arc's point at the same swept
      // angle (a walker that goes straight for 3 m is 28° off on a 2 m arc; one on it, 0°).
      terms.headingError = angleDegrees(dm.atan2(my, mx), (side * swept) / 2);
    } else {
      terms.distance = st.command === 'still' ? -dm.hypot3(mx, my, 0) : mx;
      terms.headingError = st.command === 'still' || dm.hypot3(mx, my, 0) < 1e-6 ? 0 : angleDegrees(dm.atan2(my, mx), 0);
    }
    terms.stepPeriod = this.periodCount > 0 ? this.periodSum / this.periodCount : NaN;
    let offset = 0;
    const n = this.postureSums.length;
    if (terms.physicsSteps > 0) for (let p = 0; p < n; p++) offset += Math.abs(this.postureSums[p]) / terms.physicsSteps / n;
    terms.postureOffset = offset;
    return { ...terms };
  }

  private trackSwept(hx: number, hy: number): void {
    const st = this.settings;
    const side = st.command === 'left' ? 1 : -1;
    const raw = dm.atan2(hx - this.x0, side * (this.y0 + side * st.turnRadius - hy));
    let d = raw - this.sweptRaw;
    if (d > Math.PI) d -= 2 * Math.PI;
    else if (d < -Math.PI) d += 2 * Math.PI;
    this.swept += d;
    this.sweptRaw = raw;
  }

  private countSteps(forces: ArrayLike<number>): void {
    const st = this.settings;
    const n = this.feetCount;
    if (st.stepRule === 'paper') {
      // The paper: every change of the number of feet touching the ground is a step.
      let on = 0;
      for (let f = 0; f < n; f++) on += forces[f] > st.contactThreshold ? 1 : 0;
      if (on !== this.rawOnCount) this.terms.steps++;
      this.rawOnCount = on;
      return;
    }
    for (let f = 0; f < n; f++) {
      const c = forces[f] > st.contactThreshold ? 1 : 0;
      if (c !== this.footRaw[f]) {
        this.footRaw[f] = c;
        this.footSince[f] = this.t;
      }
      if (c !== this.footStable[f] && this.t - this.footSince[f] >= st.minContactTime) {
        this.footStable[f] = c;
        // A touchdown after a real flight or swing phase; with several feet, only when feet alternate.
        if (c === 1 && (n === 1 || f !== this.lastTouchdownFoot)) {
          this.terms.steps++;
          this.lastTouchdownFoot = f;
          const down = this.footSince[f];
          if (!Number.isNaN(this.footLastDown[f])) {
            this.periodSum += down - this.footLastDown[f];
            this.periodCount++;
          }
          this.footLastDown[f] = down;
        }
      }
    }
  }
}

function angleDegrees(a: number, b: number): number {
  let d = a - b;
  while (d > Math.PI) d -= 2 * Math.PI;
  while (d < -Math.PI) d += 2 * Math.PI;
  return (Math.abs(d) * 180) / Math.PI;
}
