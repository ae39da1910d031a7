/** For the scripts that take run files (or genome links): each one's runner and genome, or its error. */
import { getCharacter } from '../src/characters/registry.ts';
import { createCharacterSim } from '../src/characters/model-xml-node.ts';
import { readGenomeSource } from '../src/cli/replay.ts';
import { EpisodeRunner } from '../src/sim/episode.ts';
import { loadMujoco } from '../wasm/mujoco.ts';

export async function eachRun(sources: readonly string[], use: (source: string, runner: EpisodeRunner, genome: Float32Array) => void): Promise<void> {
  const mj = await loadMujoco();
  for (const source of sources) {
    const read = readGenomeSource(source);
    if (!read.ok) {
      console.log(`${source}: ${read.error}`);
      continue;
    }
    const { settings, genome } = read.value;
    const spec = getCharacter(settings.character);
    const sim = createCharacterSim(mj, spec);
    try {
      use(source, new EpisodeRunner(sim, spec, settings), genome);
    } finally {
      sim.dispose();
    }
  }
}
