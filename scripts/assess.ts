/**
 * Checks the best genome of run files against the gait criteria of issue 4:
 *   npx tsx scripts/assess.ts runs/*.json
 */
import { getCharacter } from '../src/characters/registry.ts';
import { createCharacterSim } from '../src/characters/model-xml-node.ts';
import { readGenomeSource } from '../src/cli/replay.ts';
import { assessGait, defaultCriteria } from '../src/sim/assess.ts';
import { EpisodeRunner } from '../src/sim/episode.ts';
import { loadMujoco } from '../wasm/mujoco.ts';

const mj = await loadMujoco();
for (const file of process.argv.slice(2)) {
  const source = readGenomeSource(file);
  if (!source.ok) {
    console.log(`${file}: ${source.error}`);
    continue;
  }
  const { settings, genome } = source.value;
  const spec = getCharacter(settings.character);
  const sim = createCharacterSim(mj, spec);
  const runner = new EpisodeRunner(sim, spec, settings);
  const a = assessGait(runner, genome, defaultCriteria(spec.id, settings.fitness.command));
  const n = a.nominal;
  const fails = Object.entries(a.passes).filter(([, ok]) => !ok).map(([k]) => k);
  console.log(
    `${file}: ${a.success ? 'SUCCESS' : 'fail (' + fails.join(', ') + ')'}  d=${n.terms.distance.toFixed(2)} m  heading ${n.terms.headingError.toFixed(1)}°  ` +
      `touchdowns ${n.rhythm.touchdowns} period ${n.rhythm.period.toFixed(2)} s maxGap ${n.rhythm.maxGap.toFixed(2)} s  penalty ${n.noPenalty ? 'none' : n.terms.penaltyTime.toFixed(2) + ' s'}  ` +
      `perturbed [${a.perturbed.map((p) => p.terms.distance.toFixed(1) + (p.noPenalty ? '' : '!')).join(' ')}]  fitness ${n.fitness.toFixed(1)}`,
  );
  sim.dispose();
}
