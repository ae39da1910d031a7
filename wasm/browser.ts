/**
 * The browser's way to load MuJoCo. Vite turns the `?url` import into the hashed URL of the
 * emitted `mujoco.wasm` asset (relative to the page under `base: './'`), so the glue fetches
 * the binary from where the build put it, not from next to a module that was bundled away.
 */
import wasmUrl from '@mujoco/mujoco/mujoco.wasm?url';
import { loadMujoco, type Mujoco } from './mujoco.ts';

/** Loads MuJoCo once for this browser thread; later calls return the same module. */
export function loadMujocoInBrowser(): Promise<Mujoco> {
  // The dev server's URL is root-relative ('/node_modules/…'): resolved against this module, not
  // the page, so that a widget embedded in a page of another origin finds it (a built one is absolute).
  return loadMujoco({ wasmUrl: new URL(wasmUrl, import.meta.url).href });
}
