/**
 * `evogait replay`: re-runs a genome (from a run file, a genome URL or a bare fragment) in
 * this thread and prints the fitness terms; optionally writes the trajectory.
 */
import { readFileSync, existsSync } from 'node:fs';
import { characterIds, getCharacter } from '../characters/registry.ts';
import { createCharacterSim } from '../characters/model-xml-node.ts';
import { checkGenome, decodeGenomeFragment } from '../core/genome-url.ts';
import type { Result, Settings } from '../core/settings.ts';
import { EpisodeRunner, type EpisodeResult } from '../sim/episode.ts';
import type { FitnessTerms } from '../core/fitness.ts';
import { controllerShape } from '../sim/sensors.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { describeModel, motionRecorder, type Motion } from '../export/motion.ts';
import { writeReplacing } from './output-path.ts';
import type { Sim } from '../sim/sim.ts';
import { parseRunFile } from '../evaluate/run-file.ts';

export interface Trajectory {
  timestep: number;
  model: string;
  qpos: number[][];
  ctrl: number[][];
}

/**
 * A run file path, a URL with a `#genome=` fragment, or the fragment itself, with the
 * fingerprint of the model it was made on where it records one. From a run file also the
 * terms of its best's nominal episode as the run recorded them, or `unscored` where the run
 * scored no genome.
 */
export function readGenomeSource(source: string): Result<{ settings: Settings; genome: Float32Array; model?: string; recorded?: FitnessTerms; unscored?: true }> {
  const hash = source.indexOf('#');
  if (hash >= 0 || source.startsWith('genome=')) {
    return decodeGenomeFragment(hash >= 0 ? source.slice(hash) : source, characterIds);
  }
  if (/^[a-z][a-z0-9+.-]*:\/\//i.test(source)) return { ok: false, error: `the address ${source.slice(0, 80)} has no #genome=… fragment: copy the whole link that Share gives` };
  if (!existsSync(source)) return { ok: false, error: `no such file: ${source} (give a run.json, a genome URL or a #genome=… fragment)` };
  let text: string;
  try {
    text = readFileSync(source, 'utf8');
  } catch (err) {
    return { ok: false, error: `cannot read ${source}: ${err instanceof Error ? err.message : String(err)}` };
  }
  const run = parseRunFile(text, characterIds);
  if (!run.ok) return { ok: false, error: `${source}: ${run.error}` };
  const { settings, best, model } = run.value;
  // A run whose every evaluation failed keeps its first genome as the best, with empty terms: no record to compare.
  const record = Number.isFinite(best.fitness) ? { recorded: best.terms } : { unscored: true as const };
  return { ok: true, value: { settings, genome: Float32Array.from(best.genome), ...(model ? { model } : {}), ...record } };
}

/**
 * Why a replay does not match its run's record, or '' when it does. An episode is a pure
 * function of (genome, settings, model, code), so a difference means the character's model or
 * evogait's episode code changed since the run (as the biped's hips did in session 8).
 */
export function replayMismatch(replayed: FitnessTerms, recorded: FitnessTerms | undefined): string {
  if (!recorded) return '';
  const same = replayed.distance === recorded.distance && replayed.sumZ === recorded.sumZ && replayed.physicsSteps === recorded.physicsSteps;
  if (same) return '';
  return `this replay differs from the run's record (distance ${replayed.distance.toFixed(3)} m, recorded ${recorded.distance.toFixed(3)} m): the character's model or evogait's episode code changed since the run was evolved`;
}

/** What a replay keeps beside the terms: the trajectory (qpos and ctrl per step), the motion for export at `motionFps`. */
export interface ReplayRecording {
  trajectory?: boolean;
  motionFps?: number;
}

/** One episode of `genome`, with whatever `recording` asks kept from that same episode. */
export async function replay(settings: Settings, genome: Float32Array, recording: ReplayRecording = {}): Promise<{ result: EpisodeResult; trajectory?: Trajectory; motion?: Motion }> {
  const spec = getCharacter(settings.character);
  const problem = checkGenome(controllerShape(spec, settings.controller), genome);
  if (problem) throw new Error(problem);
  const sim = createCharacterSim(await loadMujoco(), spec);
  try {
    const runner = new EpisodeRunner(sim, spec, settings);
    const trajectory: Trajectory | undefined = recording.trajectory ? { timestep: sim.timestep, model: spec.modelFile, qpos: [], ctrl: [] } : undefined;
    const motion = recording.motionFps === undefined ? undefined : { model: describeModel(sim, spec.id), recorder: motionRecorder(sim, recording.motionFps) };
    const observe = trajectory || motion ? (s: Sim) => {
      if (trajectory) {
        trajectory.qpos.push(Array.from(s.views.qpos));
        trajectory.ctrl.push(Array.from(s.views.ctrl));
      }
      motion?.recorder.onStep(s);
    } : undefined;
    const result = runner.run(genome, observe);
    return { result, trajectory, motion: motion && { model: motion.model, frames: motion.recorder.frames } };
  } finally {
    sim.dispose();
  }
}

export function formatTerms({ fitness, terms }: EpisodeResult): string {
  const rows: [string, string][] = [
    ['fitness Z', fitness.toFixed(4)],
    ['Σ Z(t)', terms.sumZ.toFixed(4)],
    ['Σ d(t)', terms.sumD.toFixed(4)],
    ['Σ e(t)', terms.sumE.toFixed(2)],
    ['steps s', String(terms.steps)],
    ['step period (s)', Number.isNaN(terms.stepPeriod) ? '—' : terms.stepPeriod.toFixed(3)],
    ['penalty time (s)', terms.penaltyTime.toFixed(3)],
    ['distance along target (m)', terms.distance.toFixed(3)],
    ['heading error (°)', terms.headingError.toFixed(1)],
    ['final distance to target (m)', terms.finalError.toFixed(3)],
    ['fell', terms.fell ? 'yes' : 'no'],
    ['non-foot floor contact', terms.floorContact ? 'yes' : 'no'],
    ['unstable', terms.unstable || 'no'],
    ['ineligible (CPG silent)', terms.ineligible ? 'yes' : 'no'],
    ['duration (s)', terms.duration.toFixed(3)],
    ['physics steps', String(terms.physicsSteps)],
  ];
  const width = Math.max(...rows.map(([k]) => k.length));
  return rows.map(([k, v]) => `${k.padEnd(width)}  ${v}`).join('\n');
}

export function writeTrajectory(path: string, trajectory: Trajectory): void {
  writeReplacing(path, JSON.stringify(trajectory) + '\n');
}
