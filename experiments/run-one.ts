/**
 * One cell of the results table for one seed: evolve with the preset plus a variant, and
 * check the best individual against the gait criteria whenever it changes, so that the
 * generation of first success is known.
 */
import { applyPreset } from '../src/characters/presets.ts';
import { characterIds, getCharacter } from '../src/characters/registry.ts';
import { createCharacterSim } from '../src/characters/model-xml-node.ts';
import { cloneSettings, DEFAULT_SETTINGS, withSetting, type Result, type Settings } from '../src/core/settings.ts';
import { evolve, EvolutionRun, type EvolutionResult, type GenerationRecord } from '../src/evaluate/evolution.ts';
import { NodeWorkerPool } from '../src/evaluate/node-pool.ts';
import { parseRunFile } from '../src/evaluate/run-file.ts';
import type { Evaluator } from '../src/evaluate/types.ts';
import { assessGait, defaultCriteria, type Footfall, type GaitAssessment } from '../src/sim/assess.ts';
import { EpisodeRunner } from '../src/sim/episode.ts';
import type { Sim } from '../src/sim/sim.ts';
import { scanForExploits } from '../src/sim/exploits.ts';
import type { Mujoco } from '../wasm/mujoco.ts';
import { getVariant } from './variants.ts';

export interface RunPlan {
  character: string;
  command: string;
  variant: string;
  seed: number;
  /** Setting names and values put over preset and variant (the quick mode's smaller runs). */
  overrides: Record<string, number>;
  workers: number;
}

export interface AssessmentSummary {
  success: boolean;
  passes: GaitAssessment['passes'];
  distance: number;
  headingError: number;
  period: number;
  touchdowns: number;
  maxGap: number;
  noPenalty: boolean;
  fell: boolean;
  /** Distances of the disturbed starts. */
  perturbed: number[];
  fitness: number;
  /** Signs of an exploit (src/sim/exploits.ts), empty when none. */
  exploits: string[];
}

export interface RunRecord {
  plan: RunPlan;
  settings: Settings;
  history: GenerationRecord[];
  /** First generation whose best individual met every criterion, or null. */
  successAt: number | null;
  /** First generation whose best met every criterion but robustness, or null. */
  nominalAt: number | null;
  final: AssessmentSummary;
  stats: EvolutionResult['stats'];
  stopReasons: string[];
  /** The commit it was made at, and its model's fingerprint (written by `npm run experiments`; a kept run keeps its own). */
  commit?: string;
  model?: string;
}

export function planSettings(plan: RunPlan): Settings {
  let s = cloneSettings(DEFAULT_SETTINGS);
  s.character = plan.character;
  s.seed = plan.seed;
  const steps = [
    () => withSetting(s, 'command', plan.command),
    () => applyPreset(s),
    () => getVariant(plan.variant).change(s),
    ...Object.entries(plan.overrides).map(([name, value]) => () => withSetting(s, name, value)),
  ];
  for (const step of steps) {
    const r = step();
    if (!r.ok) throw new Error(`${plan.character} × ${plan.variant}: ${r.error}`);
    s = r.value;
  }
  return s;
}

export function summarise(a: GaitAssessment, exploits: string[] = []): AssessmentSummary {
  const n = a.nominal;
  return {
    success: a.success,
    passes: a.passes,
    distance: n.terms.distance,
    headingError: n.terms.headingError,
    period: n.rhythm.period,
    touchdowns: n.rhythm.touchdowns,
    maxGap: n.rhythm.maxGap,
    noPenalty: n.noPenalty,
    fell: n.terms.fell,
    perturbed: a.perturbed.map((p) => p.terms.distance),
    fitness: n.fitness,
    exploits,
  };
}

/**
 * The table's verdict on a run's best (the gait criteria and the exploit scan), and the footfall
 * of its nominal episode (for the table's gait names; not part of the verdict, which a kept run
 * must repeat bit for bit).
 */
export function assessBest(runner: EpisodeRunner, settings: Settings, genome: Float32Array): { final: AssessmentSummary; footfall: Footfall } {
  const criteria = defaultCriteria(settings.character, settings.fitness.command);
  const assessment = assessGait(runner, genome, criteria);
  return { final: summarise(assessment, scanForExploits(runner, genome).flags), footfall: assessment.nominal.footfall };
}

/** Generations after the 0th that the kept-run check evolves again. */
export const REDONE_GENERATIONS = 2;

/**
 * A run kept from an earlier invocation, checked against what today's code makes of it: its
 * best's footfall where it is the same, or why it is not. Its best, assessed again now, must give the very verdict it recorded, bit for bit: a
 * change to the episode, fitness or assessment code shows here. And its kept start's
 * generations 0 to `REDONE_GENERATIONS`, evolved again from its seed on `evaluator`, must give
 * the best, mean and σ it recorded, bit for bit: a change to the initialisation or the strategy,
 * which leaves the kept best replaying as recorded, shows there if it shows that early (a target
 * success rate 0.21 instead of 0.2 did in 2 of 5 quadruped runs, and in none of the monoped's,
 * whose σ sits at its floor). A sample of the run, not a proof: with the replay, 1.3 s a run on
 * 2 cores, 3 minutes for the 135 of the full table. The settings and the model are
 * compared before this. `sim` must be the record's character's; an episode resets it, so one
 * serves every kept run of a character.
 */
export async function checkKeptRun(sim: Sim, evaluator: Evaluator, record: RunRecord, runFileText: string | undefined): Promise<Result<Footfall>> {
  const not = (error: string): Result<Footfall> => ({ ok: false, error });
  if (runFileText === undefined) return not('its run file is missing');
  const file = parseRunFile(runFileText, characterIds);
  if (!file.ok) return not(`its run file is unreadable (${file.error})`);
  const spec = getCharacter(record.settings.character);
  const { final: now, footfall } = assessBest(new EpisodeRunner(sim, spec, record.settings), record.settings, Float32Array.from(file.value.best.genome));
  if (JSON.stringify(now) !== JSON.stringify(record.final)) {
    return not(`its best replays differently today (distance ${now.distance.toFixed(3)} m, recorded ${record.final.distance.toFixed(3)} m; fitness ${now.fitness}, recorded ${record.final.fitness}): the code changed what it makes`);
  }
  const run = await EvolutionRun.begin(record.settings, spec, evaluator, file.value.starts?.chosen ?? 0);
  const redo = Math.min(REDONE_GENERATIONS, record.history.length - 1);
  while (run.state.generation < redo) await run.next();
  // Through JSON, as the record was written (a NaN is null there).
  const differs = run.history.findIndex((h, g) => JSON.stringify(h) !== JSON.stringify(record.history[g]));
  if (differs < 0) return { ok: true, value: footfall };
  const [was, is] = [record.history[differs], run.history[differs]];
  return not(`its generation ${differs} evolves differently today (best ${is.best}, mean ${is.mean}, σ ${is.sigma}; recorded ${was.best}, ${was.mean}, ${was.sigma}): the initialisation or the strategy changed what it makes`);
}

export async function runOne(mj: Mujoco, plan: RunPlan, log: (line: string) => void = () => {}): Promise<{ record: RunRecord; result: EvolutionResult; footfall: Footfall }> {
  const settings = planSettings(plan);
  const spec = getCharacter(settings.character);
  const criteria = defaultCriteria(spec.id, settings.fitness.command);
  const sim = createCharacterSim(mj, spec);
  const runner = new EpisodeRunner(sim, spec, settings);
  const pool = new NodeWorkerPool({ workers: plan.workers });
  let successAt: number | null = null;
  let nominalAt: number | null = null;
  let lastAssessed = NaN;
  try {
    const result = await evolve(settings, spec, pool, {
      onGeneration: (p) => {
        if (successAt !== null || Object.is(p.bestSoFar.fitness, lastAssessed)) return;
        lastAssessed = p.bestSoFar.fitness;
        const a = assessGait(runner, p.bestSoFar.genome, criteria);
        if (nominalAt === null && a.passes.distance && a.passes.noPenalty && a.passes.rhythmic && a.passes.straight) {
          nominalAt = p.generation;
          log(`  all but robustness at generation ${p.generation}`);
        }
        if (a.success) {
          successAt = p.generation;
          log(`  success at generation ${p.generation}`);
        }
      },
    });
    const { final, footfall } = assessBest(runner, settings, result.best.genome);
    const record: RunRecord = {
      plan,
      settings,
      history: result.history,
      successAt,
      nominalAt,
      final,
      stats: result.stats,
      stopReasons: result.stopReasons.map((r) => r.reason),
    };
    return { record, result, footfall };
  } finally {
    await pool.close();
    sim.dispose();
  }
}
