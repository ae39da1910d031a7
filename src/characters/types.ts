/** The character description lives in the pure core, so sim and evaluate need not import characters. */
export type { CharacterId, CharacterSpec, Foot, JointInput } from '../core/character.ts';
