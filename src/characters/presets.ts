/**
 * Presets per character × command (paper §5: presets instead of hand-tuning): the settings a
 * run starts from, by settings-schema name. The CLI, the app and the experiments apply them
 * before any explicit value. Each value was chosen by the runs recorded in EXPERIMENTS.md.
 */
import { COMMANDS, type Command } from '../core/fitness.ts';
import { DEFAULT_SETTINGS, getSetting, withSetting, type Result, type Settings } from '../core/settings.ts';
import { characterIds } from './registry.ts';
import type { CharacterId } from './types.ts';

export type Preset = Readonly<Record<string, number | string | boolean>>;

/** What every character × command shares. */
const COMMON: Preset = {};

/** Per character, for every command; then per command where turning needs its own. */
const BY_CHARACTER: Readonly<Record<CharacterId, Preset>> = {
  // σ kept ≥ 0.2 (default floor 0.05): at 0.05 the 1/5 rule pins σ to the floor by generation
  // 20 and the hopper stays hopping on the spot (0.57 m after 300 generations, seed 1); with
  // 0.2 the same seed hopped 4.9 m in 120. Those hops fell to any push. Reflexes beside the CPG
  // (foot placement from the head's velocity within a step), then from generation 50 two
  // disturbed trials per evaluation, their starts drawn afresh every 5 generations, made them
  // robust in 3 of 5 seeds by generation 350 before the vibration guard, in 4 of 5 when those
  // runs went on to 550 under it; fresh runs of that recipe in 2 of 5, mean robustness 48 %
  // (EXPERIMENTS.md, "Robust hopping"). μ 50 pays for the trials. With the reflexes gated by
  // foot contact (stance and flight rows), the initial CPGs at the hop's period (0.5 s, not
  // 0.8) and 1000 generations, 3 of 5 seeds met every criterion within 8–9½ minutes, mean
  // robustness 71 %, the hoppers' 83–93 %; seed 5 finds no hop (EXPERIMENTS.md, "Session 11").
  // About one start in four finds no hop before the trials begin, so three independent starts
  // compete until then and the best goes on: all 5 seeds met every criterion in 8–9¼ minutes,
  // mean robustness 88 % (EXPERIMENTS.md, "Session 12").
  monoped: {
    'step-size': 0.2,
    'min-step-size': 0.2,
    generations: 1000,
    'stall-window': 60,
    reflexes: true,
    'reflex-gate': true,
    'cpg-period': 0.5,
    population: 50,
    trials: 3,
    'trials-from': 50,
    'trials-resample': 5,
    starts: 3,
    'starts-generations': 50,
  },
  // The monoped's recipe: reflexes, σ ≥ 0.2, then disturbed trials. The biped's ankles are only
  // a little stiffer than gravity's toppling (500 against 425 N m/rad): it stands with zero
  // targets, but a rhythm of even a tenth of the initial amplitude topples it backwards within
  // 2 s, and through the CPG alone the sensors cannot catch that. The paper's settings fell
  // (seed 1, 600 generations: −0.7 m); reflexes at σ 0.05 stood and shuffled 2.3 m. With
  // reflexes and σ ≥ 0.2 seeds 1–3 walked 3.6–5.1 m, penalty-free, rhythmic and not robust.
  // With the trials from generation 80 as well, seed 1 met every criterion at generation 250
  // (5.06 m, 4/5 disturbed starts, 80 % of 40), in 24 minutes on a 2.0 GHz Xeon; seeds 2–5 did
  // not (session 8), and from nearly every disturbed start they failed they fell sideways. With
  // the hips 0.14 m apart instead of 0.2 (biped.xml) all five seeds walk 4.4–5.7 m penalty-free,
  // robust from 46 % of disturbed starts on average (24 % before), and seed 4 meets every
  // criterion in 8 minutes; 1 seed of 5, not 4 (EXPERIMENTS.md, "Session 8"). A gain of 5 on
  // the tilt inputs (38 % on average) or the feet 0.10 m apart (54 %) did no better beyond the
  // seeds' spread, 1 of 5 each ("Session 9"). Most of its gaits stand a sideways push at the
  // start one way and fall to it the other; harder training shoves (trial-scale 1.5, 38 %) and
  // mirrored pairs of trials (trial-pairs, 40 %) made 0 of 5 each ("Session 27"). Trials begun
  // at other phases (trial-cpg-lead 1: 1 of 5, 30 %; with pairs 0 of 5, 33 %) showed the weak
  // side moving with the stride's phase at the push ("Session 28"). Every gait so far limps, and
  // during the walk its weak side is its own; a mirror-symmetric controller (neurons 4, mirror
  // swap) evolved symmetric gaits that met every criterion in 4 of 5 seeds, but in 15-23 minutes
  // on a slow host ("Session 29"); its robust runs are 45-48 M physics steps, 611.6-727.4 s at
  // 63-74 k steps/s ("Session 30"). At 150 generations its walls fit (212-420 s) and 3 of 5 seeds met
  // every criterion; the antiphase mirror with the default 3 neurons, 1 of 4 ("Session 30"). Two
  // trials (239-552 s) or μ 50 (161-406 s) fit as well and made 3 of 5 each ("Session 31"). A
  // fitness weight on the legs' posture offset, or μ 75, did no better; with the nominal
  // episodes no longer run twice, the 250-generation swap took 530-626 s ("Session 32"). With
  // the contacts as explicit pairs (8 % faster steps, the same bits) its four robust seeds took
  // 460-522 s ("Sessions 33-34"): the preset since.
  biped: {
    neurons: 4,
    mirror: 'swap',
    reflexes: true,
    'step-size': 0.2,
    'min-step-size': 0.2,
    generations: 250,
    'stall-window': 100,
    trials: 3,
    'trials-from': 80,
    'trials-resample': 5,
  },
  // σ ≥ 0.2 and μ 50 rather than the paper's 250 (a generation costs a fifth): with μ 100 and
  // 150 generations seed 1 walked 3.7 m, straight (8°) and penalty-free, not robustly
  // (EXPERIMENTS.md, tuning log). The monoped's recipe, reflexes and from generation 50 two
  // disturbed trials drawn afresh every 5, for 250 generations, made 2 seeds of 5 meet every
  // criterion; the others were too slow, veered or were not robust (sessions 3–9). With three
  // independent starts compared at generation 25, seeds 1–4 met every criterion in 329–589 s
  // (seed 4 with 11 s to spare) and seed 5 was not robust: 4 of 5, mean robustness 69 %
  // (EXPERIMENTS.md, "Session 12" and "Session 13"). Its gaits matched none of the four-footed
  // patterns, and P, the offset of the left legs' mean angles from the right's, was 0.27–1.12.
  // Mirrored (antiphase, the spine on the midline), all 5 seeds met every criterion, robust
  // from 90–100 % of 40 disturbed starts against 53–93 %, and two trot (P ≤ 0.013; "Session
  // 46"; a third read as a trot by the footfall measure before session 51): the preset since
  // session 47.
  quadruped: {
    mirror: 'antiphase',
    reflexes: true,
    population: 50,
    'step-size': 0.2,
    'min-step-size': 0.2,
    generations: 250,
    'stall-window': 60,
    trials: 3,
    'trials-from': 50,
    'trials-resample': 5,
    starts: 3,
    'starts-generations': 25,
  },
};
// The biped's mirror ties each leg's weights to the other's, so a mirrored controller has no
// side to turn to unless an input says which: the turn input (+1 left, −1 right), which the
// mirror negates. Untied (CPG 3), seed 1 turned both ways without a penalty and robust from 13
// and 20 % of 40 disturbed starts (session 8). Mirrored with the turn input, 2 of 5 seeds met
// every criterion turning left, robust from 68 and 60 %; told to turn right, the same genomes
// turn the mirror image of their left turn (robust from 63 and 65 %, though 2 and 1 of their 5
// assessment starts) (EXPERIMENTS.md, "Session 35"). Evolving a right turn is the mirror image
// of evolving a left one, its disturbances drawn from the same, mirror-symmetric distribution.
// Three starts compared at generation 50 and five trials made 2 of 5 left and 1 of 5 right,
// robust from 55–73 %; at 400 generations 4 of 5 left and, the same genomes, 2 of 5 right
// (EXPERIMENTS.md, "Session 36"), in 43–52 minutes on 1 worker: the preset since session 37.
// At 600 generations 3 of 5 each way, robust from 63 and 65 % on average against 59 and 60 %
// ("Session 37"), half as long again, so the preset stops at 400. Evolved on it to turn right as
// such, 3 of 5 seeds met every criterion ("Session 38"): 7 of its 10 runs turn as asked. With
// nine trials instead of five, seeds 3 and 4 met every criterion both ways, robust from 85–93 %,
// at twice the time ("Session 39"), and so did seeds 1 and 2, robust from 80–88 % ("Session
// 40"). Seed 5 right fails on nine trials as on five (4 of 5 right), and seeds 1 and 3 left
// fail, so nine trials reach at most 3 of 5 turning left; over the eight seeds run both ways they
// passed 10 of 16 verdicts against five trials' 9, for twice the time ("Session 41"). The preset
// keeps five. At generation 50 the trials (from 80) have not begun, so the comparison cannot
// see which start copes with disturbed starts; compared at 120 instead, 4 of 5 seeds meet every
// criterion each way (left 1, 2, 3, 5; right 1, 2, 4, 5), robust from 55–95 % of 40 starts:
// seven runs keep the start they kept at 50, and so end bit for bit as they did, left seeds 1
// and 4 and right seed 5 keep another, and left seed 4's then fails ("Sessions 42–43"). It costs
// 28 % more evaluations and 10–41 % more physics steps: 76–82 minutes of evaluation on 1
// worker, with other runs sharing the machine.
const BIPED_TURN: Preset = { 'turn-input': true, starts: 3, 'starts-generations': 120, trials: 5, generations: 400 };
// The quadruped's turns keep its preset's antiphase mirror, with the turn input. Evolved to turn
// left so, 5 of 5 seeds met every criterion, robust from 93–100 % of 40 starts, and the same
// genomes told to turn right met every criterion too, robust from 93–100 % (EXPERIMENTS.md,
// "Session 50"). Untied (its turn preset until then; sessions 13 and 22), 4 of 5 each way, robust
// from 83–100 % where they passed, some on three feet; untied with the turn input, 2 of 5 left and
// none told to turn right ("Session 51").
const QUADRUPED_TURN: Preset = { 'turn-input': true };
const BY_COMMAND: Readonly<Partial<Record<CharacterId, Partial<Record<Command, Preset>>>>> = {
  biped: { left: BIPED_TURN, right: BIPED_TURN },
  quadruped: { left: QUADRUPED_TURN, right: QUADRUPED_TURN },
};

/**
 * Every name some preset sets, at its default value: each preset states them all, so that
 * applying one over another (the page switching character or command) leaves nothing of the
 * first behind — the monoped's 0.5 s CPG period, say, in the biped's run.
 */
const EVERY_PRESET: readonly Preset[] = [COMMON, ...Object.values(BY_CHARACTER), ...Object.values(BY_COMMAND).flatMap((byCommand) => Object.values(byCommand ?? {}))];
const PRESET_NAMES = new Set(EVERY_PRESET.flatMap((preset) => Object.keys(preset)));
const DEFAULTS: Preset = Object.fromEntries([...PRESET_NAMES].map((name) => [name, getSetting(DEFAULT_SETTINGS, name) as Preset[string]]));

export const PRESETS: Readonly<Record<CharacterId, Readonly<Record<Command, Preset>>>> = Object.fromEntries(
  characterIds.map((id) => [id, Object.fromEntries(COMMANDS.map((command) => [command, { ...DEFAULTS, ...COMMON, ...BY_CHARACTER[id], ...BY_COMMAND[id]?.[command] }]))]),
) as Record<CharacterId, Record<Command, Preset>>;

/** `settings` with the preset of its character and command applied (only the names `applies` accepts, if given). */
export function applyPreset(settings: Settings, applies: (name: string) => boolean = () => true): Result<Settings> {
  const preset = PRESETS[settings.character as CharacterId]?.[settings.fitness.command];
  if (!preset) return { ok: false, error: `no preset for ${settings.character} × ${settings.fitness.command}` };
  let next = settings;
  for (const [name, value] of Object.entries(preset)) {
    if (!applies(name)) continue;
    const r = withSetting(next, name, value);
    if (!r.ok) return { ok: false, error: `preset ${settings.character} × ${settings.fitness.command}: ${r.error}` };
    next = r.value;
  }
  return { ok: true, value: next };
}
