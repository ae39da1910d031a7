/**
 * Reads a character's MJCF from public/models/ under Node (CLI, tests, worker_threads). The
 * browser fetches the same file by URL instead.
 */
import { readFileSync } from 'node:fs';
import type { Mujoco } from '../../wasm/mujoco.ts';
import { modelFingerprint } from '../core/model-fingerprint.ts';
import { Sim } from '../sim/sim.ts';
import { getCharacter } from './registry.ts';
import type { CharacterSpec } from './types.ts';

/**
 * The MJCF text of `spec.modelFile`. Throws when it is not the model whose fingerprint the spec
 * records: every run file written from it would otherwise name a model it was not evolved on.
 */
export function readModelXml(spec: CharacterSpec): string {
  const xml = readFileSync(new URL(`../../public/models/${spec.modelFile}`, import.meta.url), 'utf8');
  const found = modelFingerprint(xml);
  if (found !== spec.modelFingerprint) {
    throw new Error(
      `public/models/${spec.modelFile} has changed: its fingerprint is ${found}, but the ${spec.id}'s spec records ${spec.modelFingerprint}. ` +
        `Links and run files carry it, so that a gait evolved on another version of the model says so: set modelFingerprint to '${found}' in src/characters/${spec.id}.ts.`,
    );
  }
  return xml;
}

/**
 * Compiles the character's model (or `xml`, if given) into a `Sim`; the caller owns it and
 * must `dispose()` it. A model that does not compile throws a `ModelError` naming the
 * character and carrying MuJoCo's message.
 */
export function createCharacterSim(mj: Mujoco, spec: CharacterSpec, xml: string = readModelXml(spec)): Sim {
  return Sim.fromXml(mj, xml, spec.id);
}

/**
 * A character's spec and MJCF by id, read from the registry and the file system: the
 * evaluators' character source under Node. Throws for an unknown id (naming the valid ones).
 */
export function nodeCharacterSource(id: string): { spec: CharacterSpec; xml: string } {
  const spec = getCharacter(id);
  return { spec, xml: readModelXml(spec) };
}
