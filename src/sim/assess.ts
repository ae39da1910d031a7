/**
 * Is an evolved controller a gait? The success measure of the experiments (issue 4), applied
 * to one genome: the nominal episode must travel far enough along the target without ever
 * entering a penalty state, with rhythmic foot contacts (and straight, where asked), and the
 * gait must survive disturbed starts. Everything here is measured on real episodes; nothing is
 * read from the fitness alone, which an exploit could inflate.
 */
import { createRng } from '../core/random.ts';
import type { FitnessTerms } from '../core/fitness.ts';
import type { EpisodeRunner, StartPerturbation } from './episode.ts';
import { perturbedStart } from './perturb.ts';

export interface GaitCriteria {
  /** Distance along the target (m) the nominal and the perturbed episodes must reach. */
  minDistance: number;
  /** Longest allowed time (s) without a touchdown of any foot, after the first second. */
  maxContactGap: number;
  /** Fewest touchdowns (all feet) that count as rhythm. */
  minTouchdowns: number;
  /** Largest heading error (degrees) at the end; Infinity where straightness is not asked. */
  maxHeadingError: number;
  /**
   * Largest heading error (degrees) at the end of a disturbed start that still counts: a turn
   * must still follow the arc, else a walker circling near its centre sweeps the angle of 3 m
   * along it in a few steps. Infinity walking forward, where the issue asks the distance alone.
   */
  maxPerturbedHeadingError: number;
  /** Disturbed starts, and how many of them must still reach `minDistance`. */
  perturbedStarts: number;
  minPerturbedSuccesses: number;
}

/**
 * Issue 4's bar: 3 m along the target, rhythmic, no penalty, 4 of 5 disturbed starts; the
 * quadruped walking forward ends within 10° of straight. Turning (our measure): 3 m along the
 * arc, and the displacement within 15° of the chord to the arc at the angle swept — a walker
 * that goes straight for 3 m instead of turning is 28° off a 2 m-radius arc — from the nominal
 * start and from each disturbed start that counts.
 */
export function defaultCriteria(characterId: string, command: string): GaitCriteria {
  const turning = command === 'left' || command === 'right';
  return {
    minDistance: 3,
    maxContactGap: 1,
    minTouchdowns: 6,
    maxHeadingError: turning ? 15 : characterId === 'quadruped' && command === 'forward' ? 10 : Infinity,
    maxPerturbedHeadingError: turning ? 15 : Infinity,
    perturbedStarts: 5,
    minPerturbedSuccesses: 4,
  };
}

/** The `index`-th disturbed start of the assessment series, a pure function of (seed, index). */
export function assessmentStart(runner: EpisodeRunner, seed: number, index: number): StartPerturbation {
  return perturbedStart(runner.map, createRng(seed).fork('assessment').fork(index));
}

/** The start-up (s) the rhythm's longest gap and the footfall leave out: the first second. */
export const START_UP = 1;

export interface Rhythm {
  /** Debounced touchdowns of all feet. */
  touchdowns: number;
  /** Median time (s) between touchdowns of the same foot: the gait's period; NaN without two. */
  period: number;
  /** Longest time (s) without any touchdown after the first second, the end included. */
  maxGap: number;
}

/**
 * The footfall pattern by which gaits are told apart (Alexander & Jayes 1983), measured after
 * the first second: a biped walks with feet in antiphase on the ground more than half the time,
 * runs in antiphase with flights, and hops with both together. It describes a gait and judges
 * nothing: the criteria ask rhythm, not a kind of gait (session 35: one of the biped preset's
 * successes hops on both feet).
 */
export interface Footfall {
  /**
   * Each foot's share of the time on the floor: its touch force above the contact threshold,
   * step by step, not debounced as the touchdowns are (a jog's flights are shorter than the
   * debounce, and would read as a walk's double support).
   */
  dutyFactors: number[];
  /**
   * `pairPhases[i][j]`: the share of a cycle by which foot j's touchdowns follow foot i's, in
   * [0, 1): their circular mean, taken both ways round (j's touchdowns placed in i's cycles, and
   * i's in j's, negated), so that `pairPhases[j][i]` is `1 − pairPhases[i][j]` (mod 1) and a
   * gait's mirror image reads as its mirror image. 0 on the diagonal, for a foot with a whole
   * cycle of its own; NaN where neither foot lands within a cycle of the other.
   */
  pairPhases: number[][];
  /** The share of the time with no foot on the floor (by the same contact). */
  flight: number;
}

export type BipedGait = 'walk' | 'run' | 'hop' | 'skip' | 'none';

/** A foot on the floor less than this share of the time is held up: the gait goes on the others. */
export const HELD_UP_DUTY = 0.1;

export interface EpisodeCheck {
  terms: FitnessTerms;
  fitness: number;
  rhythm: Rhythm;
  footfall: Footfall;
  /** Never fallen, never a non-foot body on the floor, never unstable. */
  noPenalty: boolean;
}

export interface GaitAssessment {
  nominal: EpisodeCheck;
  perturbed: EpisodeCheck[];
  passes: { distance: boolean; noPenalty: boolean; rhythmic: boolean; straight: boolean; robust: boolean };
  success: boolean;
}

/**
 * Debounced touchdowns and the footfall of an episode, fed the feet's contact forces after each
 * physics step: `checkEpisode`'s, and the page's replay, which names the gait it shows.
 */
export class FootfallRecorder {
  /** Each foot's debounced touchdowns (s), in order. */
  readonly touchdowns: number[][];
  private readonly stable: Uint8Array;
  private readonly since: Float64Array;
  private readonly stance: Float64Array;
  private counted = 0;
  private flight = 0;
  private step = 0;

  constructor(
    feet: number,
    private readonly dt: number,
    private readonly contactThreshold: number,
    private readonly minContactTime: number,
  ) {
    this.stable = new Uint8Array(feet).fill(1); // every foot starts on the ground
    this.since = new Float64Array(feet);
    this.stance = new Float64Array(feet);
    this.touchdowns = Array.from({ length: feet }, () => []);
  }

  /** A recorder for the episodes of `runner`: its feet, its physics step and its settings' contact. */
  static of(runner: EpisodeRunner): FootfallRecorder {
    const { contactThreshold, minContactTime } = runner.settings.fitness;
    return new FootfallRecorder(runner.map.touchAdr.length, runner.sim.timestep, contactThreshold, minContactTime);
  }

  /** The feet's forces (fractions of the body weight) after the next physics step. */
  add(footForces: ArrayLike<number>): void {
    const { stable, since, stance, touchdowns } = this;
    const t = ++this.step * this.dt;
    const measured = t > START_UP;
    let airborne = measured;
    if (measured) this.counted++;
    for (let f = 0; f < stable.length; f++) {
      const on = footForces[f] > this.contactThreshold ? 1 : 0;
      if (on === stable[f]) {
        since[f] = t;
      } else if (t - since[f] >= Math.max(this.minContactTime, this.dt)) {
        stable[f] = on;
        since[f] = t;
        if (on) touchdowns[f].push(t);
      }
      if (measured && on) {
        stance[f]++;
        airborne = false;
      }
    }
    if (airborne) this.flight++;
  }

  /** The footfall so far (after the first second). */
  footfall(): Footfall {
    const share = (n: number): number => (this.counted ? n / this.counted : NaN);
    return { dutyFactors: Array.from(this.stance, share), pairPhases: pairPhases(this.touchdowns.map((ts) => ts.filter((t) => t > START_UP))), flight: share(this.flight) };
  }
}

/** Runs one episode, recording debounced touchdowns of every foot. */
export function checkEpisode(runner: EpisodeRunner, genome: ArrayLike<number>, perturbation?: StartPerturbation): EpisodeCheck {
  const recorder = FootfallRecorder.of(runner);
  const episode = runner.start(genome, perturbation);
  while (!episode.done) {
    episode.step();
    recorder.add(episode.footForces);
  }
  const { terms, fitness } = episode.result();
  return { terms, fitness, rhythm: rhythmOf(recorder.touchdowns, terms.duration), footfall: recorder.footfall(), noPenalty: penaltyFree(terms) };
}

/** Every foot's touchdowns placed in every other's cycles, as `Footfall.pairPhases`. */
export function pairPhases(touchdowns: readonly (readonly number[])[]): number[][] {
  const n = touchdowns.length;
  const phases = Array.from({ length: n }, () => new Array<number>(n).fill(NaN));
  for (let i = 0; i < n; i++) {
    if (touchdowns[i].length >= 2) phases[i][i] = 0;
    for (let j = i + 1; j < n; j++) {
      const sum = { sin: 0, cos: 0, n: 0 };
      addAngles(sum, touchdowns[i], touchdowns[j], 1);
      addAngles(sum, touchdowns[j], touchdowns[i], -1);
      if (sum.n === 0) continue;
      phases[i][j] = phaseOf(sum.sin, sum.cos);
      const back = 1 - phases[i][j]; // exactly 1 for a phase of 0, or one too small to change 1
      phases[j][i] = back === 1 ? 0 : back;
    }
  }
  return phases;
}

/** Adds to `sum` the angles, times `sign`, at which the touchdowns `ts` fall in the cycles between successive `cycles` (both in order). */
function addAngles(sum: { sin: number; cos: number; n: number }, cycles: readonly number[], ts: readonly number[], sign: 1 | -1): void {
  let i = 0;
  for (const t of ts) {
    while (i + 1 < cycles.length && cycles[i + 1] <= t) i++;
    if (i + 1 >= cycles.length || cycles[i] > t) continue; // before the first cycle or after the last
    const angle = (sign * 2 * Math.PI * (t - cycles[i])) / (cycles[i + 1] - cycles[i]);
    sum.sin += Math.sin(angle);
    sum.cos += Math.cos(angle);
    sum.n++;
  }
}

/**
 * A two-footed gait by its footfall: feet within an eighth of a cycle of antiphase walk (each on
 * the floor more than half the time) or run; within an eighth of in phase they hop; between, a
 * skip (one foot follows the other closely, as in a gallop).
 */
export function bipedGait(footfall: Pick<Footfall, 'dutyFactors' | 'pairPhases'>): BipedGait {
  if (footfall.pairPhases.length !== 2) return 'none';
  const phase = footfall.pairPhases[0][1];
  if (!Number.isFinite(phase)) return 'none';
  const fromAntiphase = Math.abs(phase - 0.5);
  if (fromAntiphase <= 0.125) return footfall.dutyFactors.every((d) => d > 0.5) ? 'walk' : 'run';
  if (fromAntiphase >= 0.375) return 'hop';
  return 'skip';
}

export type QuadrupedGait = 'walk' | 'running walk' | 'trot' | 'pace' | 'bound' | 'pronk';

/** A four-beat gait with no foot on the floor for more than this share of the time runs (Hildebrand's running walk, a horse's tölt). */
const WALK_FLIGHT = 0.05;

/** How far apart two phases lie on the cycle, in [0, ½]. */
function phaseDistance(a: number, b: number): number {
  const d = Math.abs(a - b) % 1;
  return Math.min(d, 1 - d);
}

/** The circular mean of phases (shares of a cycle), in [0, 1). */
function meanPhase(phases: readonly number[]): number {
  let sin = 0;
  let cos = 0;
  for (const p of phases) {
    sin += Math.sin(2 * Math.PI * p);
    cos += Math.cos(2 * Math.PI * p);
  }
  return phaseOf(sin, cos);
}

/** The angle of (cos, sin) as a share of a turn, in [0, 1). */
function phaseOf(sin: number, cos: number): number {
  const turn = Math.atan2(sin, cos) / (2 * Math.PI);
  const wrapped = turn < 0 ? turn + 1 : turn;
  return wrapped === 1 ? 0 : wrapped; // a tiny negative angle rounds to a whole turn
}

/**
 * A four-footed gait by its footfall (Hildebrand 1965), the feet in the quadruped's order (front
 * left, front right, rear left, rear right), read from every pair's phase. The fore pair and the
 * hind pair are each half a cycle apart (symmetrical gaits) or together, within an eighth of a
 * cycle; the four readings of the lateral lag (how far each hind foot follows the fore foot of its
 * side) agree within an eighth of their mean, and the mean, within an eighth, names the gait.
 * Symmetrical: half a cycle, with the fore foot's diagonal (a trot), none (a pace), else a
 * four-beat walk (a quarter cycle either way), with flights a running walk. With each pair's feet
 * together, the pairs together pronk, and one after the other bound (the rear pair's lag grows
 * with speed). Undefined for any other pattern (a gallop's feet land close but not together), or
 * with a foot held up. Every rule reads the left and the right side alike, so a gait and its
 * mirror image get one name.
 */
export function quadrupedGait(footfall: Pick<Footfall, 'dutyFactors' | 'pairPhases'> & Partial<Pick<Footfall, 'flight'>>): QuadrupedGait | undefined {
  const { dutyFactors, pairPhases: p } = footfall;
  if (p.length !== 4 || !p.every((row) => row.every(Number.isFinite)) || dutyFactors.some((d) => d < HELD_UP_DUTY)) return undefined;
  const [fl, fr, rl, rr] = [0, 1, 2, 3];
  const near = (a: number, b: number): boolean => phaseDistance(a, b) <= 0.125;
  const pairs = near(p[fl][fr], 0) && near(p[rl][rr], 0) ? 0 : near(p[fl][fr], 0.5) && near(p[rl][rr], 0.5) ? 0.5 : undefined;
  if (pairs === undefined) return undefined;
  // Four readings of the lateral lag: each hind foot after the fore foot of its side, and after the other fore foot, less that pair's lag.
  const lags = [p[fl][rl], p[fr][rr], p[fl][rr] + pairs, p[fr][rl] + pairs];
  const lag = meanPhase(lags);
  if (!lags.every((l) => near(l, lag))) return undefined;
  if (pairs === 0) return near(lag, 0) ? 'pronk' : 'bound';
  if (near(lag, 0.5)) return 'trot';
  if (near(lag, 0)) return 'pace';
  return (footfall.flight ?? 0) > WALK_FLIGHT ? 'running walk' : 'walk';
}

/**
 * A short name for any character's footfall, for the results table: a one-footed gait hops, a
 * two-footed one is named by `bipedGait`, a four-footed one by `quadrupedGait`; another says how
 * many feet it uses.
 */
export function gaitName(footfall: Pick<Footfall, 'dutyFactors' | 'pairPhases'> & Partial<Pick<Footfall, 'flight'>>): string {
  const feet = footfall.dutyFactors.length;
  if (feet === 1) return Number.isFinite(footfall.pairPhases[0]?.[0]) ? 'hop' : 'none';
  if (feet === 2) return bipedGait(footfall);
  return (feet === 4 ? quadrupedGait(footfall) : undefined) ?? `on ${footfall.dutyFactors.filter((d) => d >= HELD_UP_DUTY).length} of ${feet} feet`;
}

/** Never fallen, never a non-foot body on the floor, never unstable: the criteria's "no penalty". */
export function penaltyFree(terms: FitnessTerms): boolean {
  return terms.penaltyTime === 0 && !terms.fell && !terms.floorContact && !terms.unstable;
}

export function rhythmOf(touchdowns: number[][], duration: number): Rhythm {
  const all = touchdowns.flat().sort((a, b) => a - b);
  const intervals = touchdowns.flatMap((ts) => ts.slice(1).map((t, i) => t - ts[i])).sort((a, b) => a - b);
  const period = intervals.length ? intervals[Math.floor(intervals.length / 2)] : NaN;
  let maxGap = 0;
  let last = START_UP;
  for (const t of all) {
    if (t > last) maxGap = Math.max(maxGap, t - last);
    last = Math.max(last, t);
  }
  maxGap = Math.max(maxGap, duration - last);
  return { touchdowns: all.length, period, maxGap };
}

/** Whether a disturbed start's episode still counts: far enough along the target, and on course where that is asked. */
export function reaches(terms: FitnessTerms, criteria: GaitCriteria): boolean {
  return terms.distance >= criteria.minDistance && terms.headingError <= criteria.maxPerturbedHeadingError;
}

/**
 * The share of `starts` disturbed starts (a series of their own, apart from training's, the
 * validation's and the assessment's) from which the gait still `reaches` (the criteria's distance):
 * the chance that one disturbed start succeeds, measured with less noise than by the
 * assessment's five. A gait that succeeds from 75 % of starts passes 4 of 5 only 63 % of the time.
 */
export function robustness(runner: EpisodeRunner, genome: ArrayLike<number>, criteria: GaitCriteria, starts = 40, seed = 1): number {
  let far = 0;
  for (let i = 0; i < starts; i++) if (reaches(runner.run(genome, undefined, robustnessStart(runner, seed, i)).terms, criteria)) far++;
  return far / starts;
}

/** The `index`-th start of the robustness series, a pure function of (seed, index). */
export function robustnessStart(runner: EpisodeRunner, seed: number, index: number): StartPerturbation {
  return perturbedStart(runner.map, createRng(seed).fork('robustness').fork(index));
}

/** The nominal episode and `criteria.perturbedStarts` disturbed ones (seeded by `seed`). */
export function assessGait(runner: EpisodeRunner, genome: ArrayLike<number>, criteria: GaitCriteria, seed = 1): GaitAssessment {
  const nominal = checkEpisode(runner, genome);
  const perturbed = Array.from({ length: criteria.perturbedStarts }, (_, i) => checkEpisode(runner, genome, assessmentStart(runner, seed, i)));
  const passes = {
    distance: nominal.terms.distance >= criteria.minDistance,
    noPenalty: nominal.noPenalty,
    rhythmic: nominal.rhythm.touchdowns >= criteria.minTouchdowns && nominal.rhythm.maxGap <= criteria.maxContactGap,
    straight: nominal.terms.headingError <= criteria.maxHeadingError,
    robust: perturbed.filter((c) => reaches(c.terms, criteria)).length >= criteria.minPerturbedSuccesses,
  };
  return { nominal, perturbed, passes, success: Object.values(passes).every(Boolean) };
}
