/** The characters, by id. Tests iterate over this registry. */
import { biped } from './biped.ts';
import { monoped } from './monoped.ts';
import { quadruped } from './quadruped.ts';
import { modelMismatch } from '../core/model-fingerprint.ts';
import type { CharacterId, CharacterSpec } from './types.ts';

export const characters: Readonly<Record<CharacterId, CharacterSpec>> = Object.freeze({ monoped, biped, quadruped });

export const characterIds: readonly CharacterId[] = Object.freeze(['monoped', 'biped', 'quadruped'] as const);

export function isCharacterId(x: unknown): x is CharacterId {
  return typeof x === 'string' && (characterIds as readonly string[]).includes(x);
}

/** The character with this id; throws an Error naming the valid ids otherwise. */
export function getCharacter(id: string): CharacterSpec {
  if (!isCharacterId(id)) {
    throw new Error(`Unknown character '${id}': valid ids are ${characterIds.join(', ')}`);
  }
  return characters[id];
}

/** The fingerprint of the character's model in this build, for the links and run files it writes. */
export function modelFingerprintOf(id: string): string {
  return getCharacter(id).modelFingerprint;
}

/** Why a gait recorded on model `recorded` may move differently in this build, or undefined (model-fingerprint.ts). */
export function modelChangeOf(id: string, recorded: string | undefined): string | undefined {
  const spec = getCharacter(id);
  return modelMismatch(id, spec.modelFingerprint, recorded, spec.equivalentFingerprints);
}

/** Whether fingerprint `recorded` is the character's model in this build, or a version that steps the same. */
export function isSameModel(id: string, recorded: string | undefined): boolean {
  return recorded !== undefined && modelChangeOf(id, recorded) === undefined;
}
