/** For the scripts that take run files (or genome links): each one's runner and genome, or its error. */
import { getCharacter } from '../src/characters/registry.ts';
import { createCharacterSim } from '../src/characters/model-xml-node.ts';
import { readGenomeSource } from '../src/cli/replay.ts';
import { COMMANDS, type Command, type FitnessTerms } from '../src/core/fitness.ts';
import { penaltyFree, reaches, robustnessStart, type GaitCriteria } from '../src/sim/assess.ts';
import { EpisodeRunner, type StartPerturbation } from '../src/sim/episode.ts';
import { loadMujoco } from '../wasm/mujoco.ts';

/**
 * `use` gets each source's runner and genome, and the fingerprint of the model the run was made
 * on where the file records one. `command`: the runner plays the genome under that command
 * instead of its own (a mirrored turner with a turn input, told to turn the other way).
 */
export async function eachRun(sources: readonly string[], use: (source: string, runner: EpisodeRunner, genome: Float32Array, model?: string) => void, command?: Command): Promise<void> {
  // A source that cannot be read is said on stderr and fails the script (exit 2), after the others ran.
  if (sources.length === 0) {
    console.error('give one or more run files or genome links');
    process.exitCode = 2;
    return;
  }
  const mj = await loadMujoco();
  for (const source of sources) {
    const read = readGenomeSource(source);
    if (!read.ok) {
      console.error(`${source}: ${read.error}`);
      process.exitCode = 2;
      continue;
    }
    const { settings, genome, model } = read.value;
    if (command) settings.fitness.command = command;
    const spec = getCharacter(settings.character);
    const sim = createCharacterSim(mj, spec);
    try {
      use(source, new EpisodeRunner(sim, spec, settings), genome, model);
    } finally {
      sim.dispose();
    }
  }
}

/** Takes `--command C` out of `args`: the command to play the runs under (their own without it). */
export function takeCommand(args: string[]): Command | undefined {
  const at = args.indexOf('--command');
  if (at < 0) return undefined;
  const command = args.splice(at, 2)[1];
  if (!COMMANDS.includes(command as Command)) throw new Error(`--command must be one of ${COMMANDS.join(', ')}, not ${JSON.stringify(command)}`);
  return command as Command;
}

/** Takes `--starts N` out of `args`: how many of the robustness series' starts a script runs (40 without it). */
export function takeStarts(args: string[]): number {
  const at = args.indexOf('--starts');
  return at >= 0 ? Number(args.splice(at, 2)[1]) : 40;
}

/** The robustness series' first `starts` starts (the robustness measure's own, seed 1). */
export function robustnessSeries(runner: EpisodeRunner, starts: number): StartPerturbation[] {
  return Array.from({ length: starts }, (_, i) => robustnessStart(runner, 1, i));
}

/** A disturbed episode's success in the scripts: the criteria's distance (on course when turning), never a penalty. */
export function succeeds(terms: FitnessTerms, criteria: GaitCriteria): boolean {
  return penaltyFree(terms) && reaches(terms, criteria);
}
