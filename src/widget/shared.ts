/**
 * What every `<evogait-player>` on a page shares: one MuJoCo module (loaded once, on first use,
 * by the one door in wasm/) and one cache of fetched models. Both are found relative to this
 * module, not to the page, so the player works from any page on any origin: the build puts the
 * .wasm under `assets/` and the models under `models/` beside `evogait-player.js`.
 */
import { loadMujocoInBrowser } from '../../wasm/browser.ts';
import type { Mujoco } from '../../wasm/mujoco.ts';
import { browserCharacterSource } from '../characters/model-xml-browser.ts';
import type { CharacterSource } from '../ui/replay.ts';

// Kept in a variable: Vite would otherwise treat `new URL('…', import.meta.url)` as an asset to bundle.
const moduleUrl = import.meta.url;
/** `models/` beside the built module; under the dev server, the public folder's. */
export const MODELS_BASE = new URL(import.meta.env.DEV ? '/models/' : 'models/', moduleUrl).href;

let characters: CharacterSource | undefined;

/** The page's one MuJoCo module. */
export function sharedMujoco(): Promise<Mujoco> {
  return loadMujocoInBrowser();
}

/** The page's one model cache: each model is fetched once however many players show it. */
export function sharedCharacterSource(): CharacterSource {
  characters ??= browserCharacterSource(MODELS_BASE);
  return characters;
}
