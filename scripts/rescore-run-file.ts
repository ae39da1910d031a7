/**
 * Re-evaluates the best genome of run files with the current code and writes its fitness,
 * terms and genome URL back (for shipped and fixture files after a change to the evaluation;
 * the history stays as the run recorded it):
 *   npx tsx scripts/rescore-run-file.ts public/genomes/*.json
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { characterIds, getCharacter, modelFingerprintOf } from '../src/characters/registry.ts';
import { createCharacterSim } from '../src/characters/model-xml-node.ts';
import { encodeGenomeFragment } from '../src/core/genome-url.ts';
import { parseRunFile } from '../src/evaluate/run-file.ts';
import { EpisodeRunner } from '../src/sim/episode.ts';
import { loadMujoco } from '../wasm/mujoco.ts';

const mj = await loadMujoco();
for (const file of process.argv.slice(2)) {
  const text = readFileSync(file, 'utf8');
  const parsed = parseRunFile(text, characterIds);
  if (!parsed.ok) throw new Error(`${file}: ${parsed.error}`);
  const { settings } = parsed.value;
  const genome = Float32Array.from(parsed.value.best.genome);
  const spec = getCharacter(settings.character);
  const sim = createCharacterSim(mj, spec);
  const result = new EpisodeRunner(sim, spec, settings).evaluate(genome);
  sim.dispose();
  const raw = JSON.parse(text);
  const before = raw.best.fitness;
  raw.best.fitness = result.fitness;
  raw.best.terms = result.terms;
  raw.model = modelFingerprintOf(settings.character);
  raw.best.url = '#' + encodeGenomeFragment(settings, genome, modelFingerprintOf(settings.character));
  writeFileSync(file, JSON.stringify(raw, null, 1) + '\n');
  console.log(`${file}: fitness ${before} → ${result.fitness} (distance ${result.terms.distance.toFixed(2)} m)`);
}
