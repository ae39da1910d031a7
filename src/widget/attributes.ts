/**
 * The attributes of `<evogait-player>`, checked: what the player should show, or a reason a
 * person can read. Values typed by page authors end up in messages only quoted and cut short,
 * and the player writes messages as text, never markup.
 */
import { characterIds, getCharacter, isCharacterId } from '../characters/registry.ts';
import type { CharacterId } from '../characters/types.ts';
import { checkGenome, decodeGenomeFragment, type SharedGenome } from '../core/genome-url.ts';
import { quote } from '../core/quote.ts';
import type { Result } from '../core/settings.ts';
import { controllerShape } from '../sim/sensors.ts';

export const CONTROLS = ['none', 'minimal', 'full'] as const;
export type ControlsMode = (typeof CONTROLS)[number];
/** `follow`: the camera follows the character (drag to orbit); `fixed`: it stays where it was framed. */
export const CAMERAS = ['follow', 'fixed'] as const;
export type CameraMode = (typeof CAMERAS)[number];

export const PLAYER_ATTRIBUTES = ['genome', 'character', 'autoplay', 'controls', 'camera'] as const;

export interface PlayerConfig {
  character: CharacterId;
  /** The genome to replay, with the settings it was evaluated with; none shows the character standing. */
  shared: SharedGenome | undefined;
  autoplay: boolean;
  controls: ControlsMode;
  camera: CameraMode;
}


function oneOf<T extends string>(name: string, value: string | null, allowed: readonly T[], fallback: T): Result<T> {
  if (value === null || value === '') return { ok: true, value: fallback };
  const v = value.trim().toLowerCase();
  if ((allowed as readonly string[]).includes(v)) return { ok: true, value: v as T };
  return { ok: false, error: `${name} must be ${allowed.join(', ')}; got ${quote(value)}` };
}

/** Reads the attributes through `get` (e.g. `el.getAttribute.bind(el)`). */
export function readPlayerAttributes(get: (name: string) => string | null): Result<PlayerConfig> {
  const controls = oneOf('controls', get('controls'), CONTROLS, 'minimal');
  if (!controls.ok) return controls;
  const camera = oneOf('camera', get('camera'), CAMERAS, 'follow');
  if (!camera.ok) return camera;
  const autoplay = get('autoplay') !== null;

  const characterText = get('character');
  let character: CharacterId | undefined;
  if (characterText !== null && characterText.trim() !== '') {
    // Read as the other attributes are: `Biped` and ` biped ` are the biped.
    const id = characterText.trim().toLowerCase();
    if (!isCharacterId(id)) return { ok: false, error: `character must be one of ${characterIds.join(', ')}; got ${quote(characterText)}` };
    character = id;
  }

  const genomeText = get('genome')?.trim();
  let shared: SharedGenome | undefined;
  if (genomeText) {
    // A whole share link works too: only its fragment matters.
    const hash = genomeText.includes('#') ? genomeText.slice(genomeText.indexOf('#')) : genomeText;
    const decoded = decodeGenomeFragment(hash, characterIds);
    if (!decoded.ok) return { ok: false, error: `genome: ${decoded.error}` };
    const { settings, genome } = decoded.value;
    const problem = checkGenome(controllerShape(getCharacter(settings.character), settings.controller), genome);
    if (problem) return { ok: false, error: `genome: it does not fit its character: ${problem}` };
    if (character && character !== settings.character) {
      return { ok: false, error: `the genome is for the ${settings.character}, but character says ${character}` };
    }
    shared = decoded.value;
    character = settings.character as CharacterId;
  }
  if (!character) return { ok: false, error: 'give a genome (the #genome=… part of a share link) or a character (one of ' + characterIds.join(', ') + ')' };
  return { ok: true, value: { character, shared, autoplay, controls: controls.value, camera: camera.value } };
}
