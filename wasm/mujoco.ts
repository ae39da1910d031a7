/**
 * The only door to MuJoCo. Every other module imports this file, never `@mujoco/mujoco`.
 *
 * Loads the official single-threaded WebAssembly build once per thread (Node main thread,
 * Node worker, browser main thread, Web Worker), compiles models from MJCF strings, and turns
 * MuJoCo's errors into `ModelError`s that name the model at fault.
 *
 * Version pinned at 3.9.0: see wasm/README.md for why.
 */
import loadModule from '@mujoco/mujoco';
import type { MainModule, MjData, MjModel } from '@mujoco/mujoco';

export type Mujoco = MainModule;
export type { MjData, MjModel };

/** The @mujoco/mujoco version this door is pinned to (checked by a test against package.json). */
export const MUJOCO_VERSION = '3.9.0';

export interface LoadOptions {
  /** Where the browser finds `mujoco.wasm` (a bundler asset URL). Node needs none. */
  wasmUrl?: string;
}

let loading: Promise<Mujoco> | undefined;

/** Loads MuJoCo once per thread; later calls return the same module. */
export function loadMujoco(options: LoadOptions = {}): Promise<Mujoco> {
  if (!loading) {
    // The emscripten glue probes `navigator` even under Node; an empty object is all it needs.
    const g = globalThis as { navigator?: unknown };
    if (g.navigator === undefined) g.navigator = {};
    const moduleOptions = options.wasmUrl
      ? { locateFile: (path: string) => (path.endsWith('.wasm') ? options.wasmUrl! : path) }
      : undefined;
    loading = loadModule(moduleOptions).catch((err: unknown) => {
      loading = undefined;
      throw new Error(`Could not load MuJoCo (WebAssembly): ${messageOf(err)}`);
    });
  }
  return loading;
}

/** A model failed to compile. `message` names the model and carries MuJoCo's own text. */
export class ModelError extends Error {
  constructor(
    readonly modelName: string,
    readonly mujocoMessage: string,
  ) {
    super(`Model '${modelName}' failed to compile: ${mujocoMessage}`);
    this.name = 'ModelError';
  }
}

/** MjModel and MjData handles made and freed through this door in this thread, for leak checks. */
const handles = { created: 0, deleted: 0 };

export function handleCounts(): { created: number; deleted: number; live: number } {
  return { ...handles, live: handles.created - handles.deleted };
}

/** Compiles an MJCF string. The caller owns the model and frees it once with `deleteHandle`. */
export function compileModel(mj: Mujoco, xml: string, modelName: string): MjModel {
  let model: MjModel;
  try {
    model = mj.MjModel.from_xml_string(xml);
  } catch (err) {
    throw new ModelError(modelName, messageOf(err).trim());
  }
  handles.created++;
  return model;
}

/** Allocates an MjData for a model. The caller owns it and frees it once with `deleteHandle`. */
export function makeData(mj: Mujoco, model: MjModel): MjData {
  const data = new mj.MjData(model);
  handles.created++;
  return data;
}

/** Frees a model or data made by this door (embind refuses a second delete of the same handle). */
export function deleteHandle(handle: MjModel | MjData): void {
  handle.delete();
  handles.deleted++;
}

/**
 * Bytes currently reserved by this thread's WebAssembly heap, read through any live view
 * (the module does not export its memory object).
 */
export function heapBytes(data: MjData): number {
  return (data.qpos as Float64Array).buffer.byteLength;
}

/** Warning counts MuJoCo has raised on this data since its last reset, by warning name. */
export function readWarnings(mj: Mujoco, data: MjData): Record<string, number> {
  const names = warningNames(mj);
  const out: Record<string, number> = {};
  // `data.warning` is a view owned by the MjData (deleting it aborts), but each `get(i)` is a
  // new handle on the WebAssembly heap: undeleted, every read leaked them, and after some 70 000
  // reads the heap grew, detaching every typed-array view in the middle of an episode.
  const stats = data.warning;
  const n = stats.size();
  for (let i = 0; i < n; i++) {
    const w = stats.get(i);
    if (!w) continue;
    try {
      if (w.number > 0) out[names[i] ?? `warning ${i}`] = w.number;
    } finally {
      w.delete();
    }
  }
  return out;
}

let cachedWarningNames: string[] | undefined;
/** mjtWarning names by value, read from the module's own enum (they differ between versions). */
function warningNames(mj: Mujoco): string[] {
  if (!cachedWarningNames) {
    const names: string[] = [];
    for (const [key, entry] of Object.entries(mj.mjtWarning as unknown as Record<string, { value?: number }>)) {
      if (key.startsWith('mjWARN_') && typeof entry?.value === 'number') names[entry.value] = key.slice('mjWARN_'.length);
    }
    cachedWarningNames = names;
  }
  return cachedWarningNames;
}

function messageOf(err: unknown): string {
  if (err instanceof Error) return err.message;
  return String(err);
}
