/**
 * Every setting of a run, in one schema that the CLI flags, the sliders and the genome URL
 * share: each numeric setting has a range and a description, and `validateSettings` refuses a
 * value outside it with a message that names the setting and its allowed range.
 */
import { quote } from './quote.ts';
import { MIRROR_KINDS, type MirrorKind } from './mirror.ts';
import { CPG_SIZES, type CpgSize } from './network.ts';
import { COMMANDS, DEFAULT_FITNESS, OBJECTIVES, type Command, type FitnessSettings, type StepRule } from './fitness.ts';

export type InitMode = 'center-crossing' | 'random';
export type StepSizeRule = 'bounded' | 'paper';
export type TrialScore = 'mean' | 'worst';
export type MirrorSetting = 'none' | MirrorKind;
export const MIRROR_SETTINGS: readonly MirrorSetting[] = ['none', ...MIRROR_KINDS];
export const TRIAL_SCORES: readonly TrialScore[] = ['mean', 'worst'];

export interface EpisodeSettings {
  /** Episode length (s). */
  seconds: number;
  /** After the first fall, the episode goes on this long, then ends (s). */
  fallGrace: number;
}

export interface ControllerSettings {
  neurons: CpgSize;
  init: InitMode;
  /** Period (s) of the initial CPGs. */
  cpgPeriod: number;
  /** Skip the physics for genomes whose CPG does not oscillate (paper §5). */
  eligibility: boolean;
  /** Direct input → output weights beside the CPG (network.ts), so sensors can act within a step. */
  reflexes: boolean;
  /**
   * With reflexes: two sets of reflex weights, one for a leg on the ground and one for it in
   * the air, switched by its foot's contact (fitness.contactThreshold).
   */
  reflexGate: boolean;
  /**
   * Gain on the head-tilt inputs (the gravity direction's x and y in the head frame, sin of the
   * pitch and roll): at 1 a tilt of 5° reads 0.09, which a weight within its bounds barely feels.
   */
  tiltGain: number;
  /**
   * A left–right mirror-symmetric controller (core/mirror.ts), 'swap' or 'antiphase': evolution
   * and the initial genomes tie each right-leg gene to its left-leg image. A training setting:
   * the genome it gives is an ordinary one and replays as any other.
   */
  mirror: MirrorSetting;
  /**
   * An input that says which way to turn: +1 for turn left, −1 for turn right, 0 walking
   * forward or standing. The mirror negates it, so a mirrored controller evolved to turn one way
   * is told to turn the other by the sign alone (session 35).
   */
  turnInput: boolean;
}

export interface EvolutionSettings {
  /** μ; 0 means the character's default (paper: 100 monoped and biped, 250 quadruped). */
  populationSize: number;
  tournamentSize: number;
  childrenPerParent: number;
  mutationProbability: number;
  initialStepSize: number;
  minStepSize: number;
  maxStepSize: number;
  stepSizeRule: StepSizeRule;
  /** Re-expand σ to its initial value after this many generations without a new best (0 = never). */
  restartAfter: number;
  maxGenerations: number;
  stallWindow: number;
  /**
   * Episodes per evaluation: the nominal start and `trials − 1` fixed disturbed ones; the
   * fitness is their mean (robust gaits). Replays and shared links show the nominal episode.
   */
  trials: number;
  /**
   * The disturbed trials count from this generation on (0 = from the start): a curriculum, so
   * that a gait is found from the nominal start first and made robust afterwards.
   */
  trialsFrom: number;
  /**
   * The fitness's symmetry weight (fitness.symmetry) counts from this generation on (0 = from
   * the start): a gait is found first, then made symmetric.
   */
  symmetryFrom: number;
  /**
   * Draw the disturbed starts afresh every this many generations (0 = never) and score the
   * parents on them anew, so that a gait cannot fit a few fixed pushes. Every generation doubles
   * the evaluations; every k adds 1/k. The stall test restarts with every fresh series.
   */
  trialsResample: number;
  /**
   * The training trials' disturbances (joint offsets and push) as a multiple of the
   * assessment's: above 1, a gait trains on harder shoves than it is tested on.
   */
  trialScale: number;
  /**
   * How an evaluation's trials make one fitness: 'mean' of their scores, or the 'worst' of them,
   * so that a gait that falls from one start scores as a faller (robustness as the worst case).
   */
  trialScore: TrialScore;
  /**
   * Pushes during each disturbed training trial besides the one at its start: this many, at
   * random moments spread over the episode, each the start's push in size, in a random
   * direction (0 = none). A gait trains on recovering from shoves mid-stride, several per
   * episode, not only from standing. The nominal trial, the validation and the assessment
   * keep none.
   */
  trialPushes: number;
  /**
   * The disturbed training trials in mirrored pairs: every second one is the one before with
   * its pushes reversed (the same joint offsets). A gait that stands a shove one way and falls
   * to it the other (most of the biped's, session 27) then pays in every evaluation, not only
   * when the draw happens to push it its weak way.
   */
  trialPairs: boolean;
  /**
   * The CPG of each disturbed training trial starts ahead by a random time in [0, this) seconds
   * (0 = off), run on the standing body's sensors before the first physics step: the gait
   * begins at another phase of its rhythm, with either foot. The biped's robustness is decided
   * by how its gait begins, always the same way without it (session 27). The nominal trial, the
   * validation and the assessment start the CPG as always.
   */
  trialCpgLead: number;
  /**
   * At the end of a run, score the leader of every series of disturbed starts anew on this
   * many held-out starts (neither training's nor the assessment's) and keep the best of them
   * (0 = off: the run ends with the leader of its last series).
   */
  validationTrials: number;
  /**
   * Independent starts: this many initial populations, each from its own random streams, each
   * evolved for `startsGenerations`; the one whose leader then scores best goes on, the others
   * are dropped (1 = a single start, the paper's). A multi-start against an unlucky
   * initialisation that never finds the gait.
   */
  starts: number;
  /** The generations each start is evolved for before the best one is kept. */
  startsGenerations: number;
  /** A helping hand: an upward force on the head, this fraction of the body weight at generation 0 … */
  assist: number;
  /** … fading linearly to none at this generation. */
  assistGenerations: number;
}

export interface Settings {
  character: string;
  seed: number;
  controller: ControllerSettings;
  episode: EpisodeSettings;
  fitness: FitnessSettings;
  evolution: EvolutionSettings;
}

export const DEFAULT_SETTINGS: Settings = {
  character: 'monoped',
  seed: 1,
  controller: { neurons: 3, init: 'center-crossing', cpgPeriod: 0.8, eligibility: true, reflexes: false, reflexGate: false, tiltGain: 1, mirror: 'none', turnInput: false },
  episode: { seconds: 10, fallGrace: 0.5 },
  fitness: { ...DEFAULT_FITNESS },
  evolution: {
    populationSize: 0,
    tournamentSize: 5,
    childrenPerParent: 2,
    mutationProbability: 0.1,
    initialStepSize: 0.1,
    minStepSize: 0.05,
    maxStepSize: 1,
    stepSizeRule: 'bounded',
    restartAfter: 25,
    maxGenerations: 100,
    stallWindow: 20,
    trials: 1,
    trialsFrom: 0,
    symmetryFrom: 0,
    trialsResample: 0,
    trialScale: 1,
    trialScore: 'mean',
    trialPushes: 0,
    trialPairs: false,
    trialCpgLead: 0,
    validationTrials: 0,
    starts: 1,
    startsGenerations: 50,
    assist: 0,
    assistGenerations: 20,
  },
};

type Section = 'controller' | 'episode' | 'fitness' | 'evolution';

/**
 * `since`: the settings version that added it; older saved settings may lack it and get the
 * default. `link`: the genome-link format that first carries an episode setting, where later
 * than `since` (core/genome-url.ts).
 */
interface NumberSpec {
  kind: 'number';
  since?: number;
  link?: number;
  section: Section | null;
  key: string;
  min: number;
  max: number;
  integer?: boolean;
  /** Whether it changes what an episode computes (and so belongs in the genome URL). */
  episode?: boolean;
  help: string;
}
interface ChoiceSpec {
  kind: 'choice';
  since?: number;
  link?: number;
  section: Section | null;
  key: string;
  choices: readonly (string | number)[];
  /** A saved value of an older version, in today's terms (a saved file is read through it). */
  upgrade?: (saved: unknown) => unknown;
  episode?: boolean;
  help: string;
}
interface FlagSpec {
  kind: 'flag';
  since?: number;
  link?: number;
  section: Section;
  key: string;
  episode?: boolean;
  help: string;
}
export type SettingSpec = NumberSpec | ChoiceSpec | FlagSpec;

/** The schema, keyed by the name a person uses (a CLI flag without dashes, a slider label). */
export const SETTINGS_SCHEMA: Readonly<Record<string, SettingSpec>> = {
  seed: { kind: 'number', section: null, key: 'seed', min: 0, max: 2 ** 32 - 1, integer: true, help: 'seed of the evolution strategy' },
  neurons: { kind: 'choice', section: 'controller', key: 'neurons', choices: CPG_SIZES, episode: true, help: 'CPG neurons (0 = reflexes only)' },
  init: { kind: 'choice', section: 'controller', key: 'init', choices: ['center-crossing', 'random'], help: 'initial genomes' },
  'cpg-period': { kind: 'number', section: 'controller', key: 'cpgPeriod', min: 0.1, max: 4, help: 'period of the initial CPGs (s)' },
  eligibility: { kind: 'flag', section: 'controller', key: 'eligibility', episode: true, help: 'skip genomes whose CPG does not oscillate' },
  reflexes: { kind: 'flag', section: 'controller', key: 'reflexes', episode: true, since: 2, help: 'direct sensor → motor weights beside the CPG (beyond the paper)' },
  'reflex-gate': { kind: 'flag', section: 'controller', key: 'reflexGate', episode: true, since: 4, help: "with reflexes: separate reflex weights for a leg on the ground and in the air, switched by its foot's contact" },
  // Version 8 saved the mirror as a flag, when the swap was the only one.
  mirror: { kind: 'choice', section: 'controller', key: 'mirror', choices: MIRROR_SETTINGS, episode: true, since: 8, link: 11, upgrade: (v) => (typeof v === 'boolean' ? (v ? 'swap' : 'none') : v), help: "a left-right mirror-symmetric controller (the biped, the quadruped): each right-leg weight tied to its left-leg image; 'swap' pairs the CPG's neurons (4 of them, or none), 'antiphase' runs the right leg on the same CPG half a cycle later (any size)" },
  'turn-input': { kind: 'flag', section: 'controller', key: 'turnInput', episode: true, since: 10, help: 'an input saying which way to turn (+1 left, -1 right, 0 forward); the mirror negates it, so a mirrored controller turns either way by its sign' },
  'tilt-gain': { kind: 'number', section: 'controller', key: 'tiltGain', min: 1, max: 20, episode: true, since: 3, help: "gain on the head-tilt inputs, the gravity direction's x and y in the head frame (1 = sin of the tilt)" },
  seconds: { kind: 'number', section: 'episode', key: 'seconds', min: 0.5, max: 120, episode: true, help: 'episode length (s)' },
  'fall-grace': { kind: 'number', section: 'episode', key: 'fallGrace', min: 0, max: 10, episode: true, help: 'time an episode goes on after a fall (s)' },
  command: { kind: 'choice', section: 'fitness', key: 'command', choices: COMMANDS, episode: true, help: 'what the target does' },
  speed: { kind: 'number', section: 'fitness', key: 'speed', min: 0, max: 5, episode: true, help: 'target speed v (m/s)' },
  radius: { kind: 'number', section: 'fitness', key: 'radius', min: 0, max: 5, episode: true, help: 'target radius r (m)' },
  eta: { kind: 'number', section: 'fitness', key: 'eta', min: 0, max: 10, episode: true, help: 'energy weight η' },
  'max-steps': { kind: 'number', section: 'fitness', key: 'maxSteps', min: 1, max: 1000, integer: true, episode: true, help: 'step cap s_max' },
  'turn-radius': { kind: 'number', section: 'fitness', key: 'turnRadius', min: 0.5, max: 100, episode: true, help: 'radius of the turning arc (m)' },
  'step-rule': { kind: 'choice', section: 'fitness', key: 'stepRule', choices: ['debounced', 'paper'], episode: true, help: 'how steps are counted' },
  'min-contact-time': { kind: 'number', section: 'fitness', key: 'minContactTime', min: 0, max: 1, episode: true, help: 'debounce time of foot contact (s)' },
  'contact-threshold': { kind: 'number', section: 'fitness', key: 'contactThreshold', min: 0, max: 1, episode: true, help: 'foot contact force as a fraction of body weight' },
  'fall-factor': { kind: 'number', section: 'fitness', key: 'fallFactor', min: 0, max: 1, episode: true, help: 'score multiplier after a fall or a body on the floor (1 = paper)' },
  objective: { kind: 'choice', section: 'fitness', key: 'objective', choices: OBJECTIVES, since: 2, help: "what is scored: 'paper' = equation (5), 'distance' = distance along the target only" },
  symmetry: { kind: 'number', section: 'fitness', key: 'symmetry', min: 0, max: 100, episode: true, since: 9, help: "weight w of the legs' posture offset P: the score is divided by 1 + w·P, P the mean |left − right| of the mirrored joints' mean angles, in ±1 per range (0 = the paper; the biped, the quadruped)" },
  population: { kind: 'number', section: 'evolution', key: 'populationSize', min: 0, max: 10000, integer: true, help: 'population size μ (0 = the character default)' },
  'tournament-size': { kind: 'number', section: 'evolution', key: 'tournamentSize', min: 1, max: 100, integer: true, help: 'tournament size' },
  'children-per-parent': { kind: 'number', section: 'evolution', key: 'childrenPerParent', min: 1, max: 20, integer: true, help: 'children per parent' },
  'mutation-probability': { kind: 'number', section: 'evolution', key: 'mutationProbability', min: 0, max: 1, help: 'probability that a gene mutates' },
  'step-size': { kind: 'number', section: 'evolution', key: 'initialStepSize', min: 1e-6, max: 10, help: 'initial mutation step size σ' },
  'min-step-size': { kind: 'number', section: 'evolution', key: 'minStepSize', min: 0, max: 10, help: 'lower bound on σ' },
  'max-step-size': { kind: 'number', section: 'evolution', key: 'maxStepSize', min: 1e-6, max: 100, help: 'upper bound on σ' },
  'step-size-rule': { kind: 'choice', section: 'evolution', key: 'stepSizeRule', choices: ['bounded', 'paper'], help: '1/5 rule within bounds, or the literal rule' },
  'restart-after': { kind: 'number', section: 'evolution', key: 'restartAfter', min: 0, max: 100000, integer: true, help: 'generations without progress before σ is re-expanded (0 = never)' },
  generations: { kind: 'number', section: 'evolution', key: 'maxGenerations', min: 1, max: 1000000, integer: true, help: 'generation cap' },
  'stall-window': { kind: 'number', section: 'evolution', key: 'stallWindow', min: 2, max: 10000, integer: true, help: 'window of the running mean that detects a stall' },
  assist: { kind: 'number', section: 'evolution', key: 'assist', min: 0, max: 1, since: 2, help: 'upward force on the head at generation 0, a fraction of the body weight, fading out (0 = none)' },
  'assist-generations': { kind: 'number', section: 'evolution', key: 'assistGenerations', min: 1, max: 10000, integer: true, since: 2, help: 'generation at which the assist has faded to none' },
  trials: { kind: 'number', section: 'evolution', key: 'trials', min: 1, max: 10, integer: true, since: 2, help: 'episodes per evaluation, from the nominal and disturbed starts (fitness = their mean)' },
  'trials-from': { kind: 'number', section: 'evolution', key: 'trialsFrom', min: 0, max: 1000000, integer: true, since: 2, help: 'generation from which the disturbed trials count (0 = from the start)' },
  'symmetry-from': { kind: 'number', section: 'evolution', key: 'symmetryFrom', min: 0, max: 1000000, integer: true, since: 9, help: 'generation from which the symmetry weight counts (0 = from the start)' },
  'trials-resample': { kind: 'number', section: 'evolution', key: 'trialsResample', min: 0, max: 10000, integer: true, since: 2, help: 'fresh disturbed starts every N generations (0 = never), the parents scored anew on them' },
  'trial-scale': { kind: 'number', section: 'evolution', key: 'trialScale', min: 0.25, max: 4, since: 2, help: "the disturbed trials' joint offsets and push as a multiple of the assessment's (1 = the same)" },
  'trial-score': { kind: 'choice', section: 'evolution', key: 'trialScore', choices: TRIAL_SCORES, since: 2, help: "an evaluation's fitness from its trials: 'mean' of their scores, or the 'worst'" },
  'trial-pushes': { kind: 'number', section: 'evolution', key: 'trialPushes', min: 0, max: 10, integer: true, since: 3, help: "pushes at random moments during each disturbed training trial, each the size of the start's push (0 = none)" },
  'trial-pairs': { kind: 'flag', section: 'evolution', key: 'trialPairs', since: 6, help: 'the disturbed training trials in mirrored pairs: every second one is the one before with its pushes reversed' },
  'trial-cpg-lead': { kind: 'number', section: 'evolution', key: 'trialCpgLead', min: 0, max: 10, since: 7, help: "each disturbed training trial's CPG starts ahead by a random time below this (s), so the gait begins at another phase (0 = off)" },
  starts: { kind: 'number', section: 'evolution', key: 'starts', min: 1, max: 20, integer: true, since: 5, help: 'independent initial populations, each evolved for starts-generations; the best goes on (1 = one start)' },
  'starts-generations': { kind: 'number', section: 'evolution', key: 'startsGenerations', min: 1, max: 100000, integer: true, since: 5, help: 'generations each start is evolved for before the best one is kept' },
  validation: { kind: 'number', section: 'evolution', key: 'validationTrials', min: 0, max: 100, integer: true, since: 2, help: 'at the end, the leader of every series scored on this many held-out disturbed starts, the best kept (0 = off)' },
};

export type Result<T> = { ok: true; value: T } | { ok: false; error: string };

function sectionOf(s: Settings, section: Section | null): Record<string, unknown> {
  return (section ? s[section] : s) as unknown as Record<string, unknown>;
}

/** Reads a setting by its schema name. */
export function getSetting(s: Settings, name: string): unknown {
  const spec = SETTINGS_SCHEMA[name];
  return sectionOf(s, spec.section)[spec.key];
}

const DECIMAL = /^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i;

/** Text read as a person writes a number (not hex, binary or `Infinity`, which Number() also reads: NaN); other values as they are. */
export function numberFromText(value: string): number;
export function numberFromText(value: unknown): unknown;
export function numberFromText(value: unknown): unknown {
  return typeof value === 'string' ? (DECIMAL.test(value.trim()) ? Number(value) : NaN) : value;
}

/** Checks one value against its spec; returns the typed value or a readable reason. */
export function checkSetting(name: string, value: unknown): Result<string | number | boolean> {
  const spec = SETTINGS_SCHEMA[name];
  if (!spec) return { ok: false, error: `unknown setting '${name}'` };
  switch (spec.kind) {
    case 'number': {
      const v = numberFromText(value);
      const range = `${spec.integer ? 'an integer' : 'a number'} from ${spec.min} to ${spec.max}`;
      if (typeof v !== 'number' || !Number.isFinite(v)) return { ok: false, error: `${name} must be ${range}; got ${quote(value)}` };
      if (spec.integer && !Number.isInteger(v)) return { ok: false, error: `${name} must be ${range}; got ${v}` };
      if (v < spec.min || v > spec.max) return { ok: false, error: `${name} must be ${range}; got ${v}` };
      return { ok: true, value: v };
    }
    case 'choice': {
      // Only primitives are compared as text: String() of an arbitrary object may throw.
      const text = typeof value === 'string' || typeof value === 'number' ? String(value) : undefined;
      const match = spec.choices.find((c) => c === value || String(c) === text);
      if (match === undefined) return { ok: false, error: `${name} must be one of ${spec.choices.join(', ')}; got ${quote(value)}` };
      return { ok: true, value: match };
    }
    case 'flag': {
      if (value === true || value === 'true' || value === 1 || value === '1') return { ok: true, value: true };
      if (value === false || value === 'false' || value === 0 || value === '0') return { ok: true, value: false };
      return { ok: false, error: `${name} must be true or false; got ${quote(value)}` };
    }
  }
}

/** A copy of `base` with one setting changed, or the reason it cannot be. */
export function withSetting(base: Settings, name: string, value: unknown): Result<Settings> {
  return withSettings(base, [[name, value]]);
}

/**
 * A copy of `base` with several settings changed together, or the reason they cannot be: the
 * whole is checked once they are all in, so that settings bound to each other (the step sizes)
 * may move together.
 */
export function withSettings(base: Settings, changes: Iterable<readonly [string, unknown]>): Result<Settings> {
  const next = cloneSettings(base);
  for (const [name, value] of changes) {
    const checked = checkSetting(name, value);
    if (!checked.ok) return checked;
    const spec = SETTINGS_SCHEMA[name];
    sectionOf(next, spec.section)[spec.key] = checked.value;
  }
  const whole = validateSettings(next);
  return whole.ok ? { ok: true, value: next } : whole;
}

export function cloneSettings(s: Settings): Settings {
  return {
    character: s.character,
    seed: s.seed,
    controller: { ...s.controller },
    episode: { ...s.episode },
    fitness: { ...s.fitness },
    evolution: { ...s.evolution },
  };
}

/**
 * Validates a whole settings object of unknown origin (a run file, the URL, a slider store):
 * every field present, typed and in range, and the cross-field rules hold.
 */
export function validateSettings(input: unknown, knownCharacters?: readonly string[]): Result<Settings> {
  if (typeof input !== 'object' || input === null) return { ok: false, error: 'settings must be an object' };
  const raw = input as Record<string, unknown>;
  if (typeof raw.character !== 'string') return { ok: false, error: 'character must be a string' };
  if (knownCharacters && !knownCharacters.includes(raw.character)) {
    return { ok: false, error: `character must be one of ${knownCharacters.join(', ')}; got ${quote(raw.character)}` };
  }
  const out = cloneSettings(DEFAULT_SETTINGS);
  out.character = raw.character;
  for (const section of ['controller', 'episode', 'fitness', 'evolution'] as const) {
    if (typeof raw[section] !== 'object' || raw[section] === null) return { ok: false, error: `settings.${section} must be an object` };
  }
  for (const [name, spec] of Object.entries(SETTINGS_SCHEMA)) {
    const saved = sectionOf(raw as unknown as Settings, spec.section)[spec.key];
    const value = spec.kind === 'choice' && spec.upgrade ? spec.upgrade(saved) : saved;
    if (value === undefined && spec.since !== undefined) continue; // older file: the default stays
    if (value === undefined) return { ok: false, error: `setting ${name} is missing` };
    // Text is how a flag or an address gives a value (checkSetting reads it); a saved one has its own type.
    if (spec.kind === 'number' && typeof value !== 'number') return { ok: false, error: `${name} must be a number; got ${quote(value)}` };
    if (spec.kind === 'flag' && typeof value !== 'boolean') return { ok: false, error: `${name} must be true or false; got ${quote(value)}` };
    if (spec.kind === 'choice' && !spec.choices.some((c) => c === value)) return { ok: false, error: `${name} must be one of ${spec.choices.join(', ')}; got ${quote(value)}` };
    const checked = checkSetting(name, value);
    if (!checked.ok) return checked;
    sectionOf(out, spec.section)[spec.key] = checked.value;
  }
  const e = out.evolution;
  if (e.populationSize === 1) return { ok: false, error: "population must be 0 (the character's default) or at least 2; got 1" };
  if (e.minStepSize > e.maxStepSize) return { ok: false, error: `min-step-size (${e.minStepSize}) must not exceed max-step-size (${e.maxStepSize})` };
  if (e.initialStepSize < e.minStepSize || e.initialStepSize > e.maxStepSize) {
    return { ok: false, error: `step-size must lie between min-step-size (${e.minStepSize}) and max-step-size (${e.maxStepSize}); got ${e.initialStepSize}` };
  }
  return { ok: true, value: out };
}

/** The names of the settings that change what an episode computes. */
export const EPISODE_SETTING_NAMES: readonly string[] = Object.entries(SETTINGS_SCHEMA)
  .filter(([, spec]) => spec.episode)
  .map(([name]) => name);

export type { Command, StepRule };
