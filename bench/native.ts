/**
 * The native side of the bench: a virtual environment at bench/.venv with the Python `mujoco`
 * package of the same version as @mujoco/mujoco, created once and reused, and a run of
 * bench/native.py on the same models and control sequences. Where Python 3 is missing or the
 * install fails, the caller gets the reason instead of figures.
 */
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const benchDir = fileURLToPath(new URL('.', import.meta.url));
/** bench/.venv (gitignored), or the folder that EVOGAIT_BENCH_VENV names. */
export const VENV_DIR = process.env.EVOGAIT_BENCH_VENV || join(benchDir, '.venv');
const venvPython = process.platform === 'win32' ? join(VENV_DIR, 'Scripts', 'python.exe') : join(VENV_DIR, 'bin', 'python');

export type PythonEnv = { ok: true; python: string; version: string; mujoco: string; installed: boolean } | { ok: false; reason: string };

function run(cmd: string, args: string[], timeoutMs = 60_000) {
  const r = spawnSync(cmd, args, { encoding: 'utf8', timeout: timeoutMs, maxBuffer: 256 * 1024 * 1024 });
  const lastLine = (s: string | null) => (s ?? '').trim().split('\n').filter(Boolean).pop() ?? '';
  const why = r.error ? r.error.message : r.status !== 0 ? lastLine(r.stderr) || lastLine(r.stdout) || `exit code ${r.status}` : '';
  return { ok: !r.error && r.status === 0, out: (r.stdout ?? '').trim(), why };
}

function mujocoVersionIn(python: string): string | undefined {
  const r = run(python, ['-c', 'import mujoco; print(mujoco.__version__)']);
  return r.ok ? r.out : undefined;
}

/**
 * A Python with `mujoco==version` in bench/.venv: reused when present, else created (unless
 * `install` is false). Progress lines go to `log`.
 */
export function ensurePython(version: string, { install = true, log = (_: string) => {} } = {}): PythonEnv {
  const system = process.env.PYTHON ?? (process.platform === 'win32' ? 'python' : 'python3');
  if (existsSync(venvPython) && mujocoVersionIn(venvPython) === version) {
    const v = run(venvPython, ['-c', 'import sys; print(sys.version.split()[0])']);
    return { ok: true, python: venvPython, version: v.out, mujoco: version, installed: false };
  }
  if (!install) return { ok: false, reason: `${VENV_DIR} has no mujoco==${version} and installing was turned off (--no-install)` };
  const probe = run(system, ['-c', 'import sys; assert sys.version_info >= (3, 9), sys.version; print(sys.version.split()[0])']);
  if (!probe.ok) return { ok: false, reason: `no usable Python 3 (${system}): ${probe.why}` };
  if (!existsSync(venvPython)) {
    log(`creating ${VENV_DIR} with ${system} ${probe.out}`);
    const venv = run(system, ['-m', 'venv', VENV_DIR], 300_000);
    if (!venv.ok) return { ok: false, reason: `could not create ${VENV_DIR}: ${venv.why}` };
  }
  log(`installing mujoco==${version} into ${VENV_DIR} (once; later runs reuse it)`);
  const pip = run(venvPython, ['-m', 'pip', 'install', '--disable-pip-version-check', '--no-input', '-q', `mujoco==${version}`], 900_000);
  if (!pip.ok) return { ok: false, reason: `pip install mujoco==${version} failed: ${pip.why}` };
  const got = mujocoVersionIn(venvPython);
  if (got !== version) return { ok: false, reason: `${VENV_DIR} imports mujoco ${got ?? '(none)'}, not ${version}` };
  const v = run(venvPython, ['-c', 'import sys; print(sys.version.split()[0])']);
  return { ok: true, python: venvPython, version: v.out, mujoco: version, installed: true };
}

export interface NativeSequence {
  name: string;
  /** Entries back to back, each `steps[i]` rows of nu controls. */
  ctrl: Float64Array;
  steps: number[];
  /** Passes of every entry per repetition. */
  passes: number;
}

export interface NativeCharacter {
  id: string;
  /** Path of the MJCF file. */
  model: string;
  nu: number;
  sequences: NativeSequence[];
}

export interface NativeResult {
  mujoco: string;
  numpy: string;
  python: string;
  characters: Record<string, { nq: number; nv: number; nu: number; sequences: Record<string, { steps_per_second: number[]; steps_per_rep: number; final_qpos: number[] }> }>;
}

/** Steps every sequence natively with mujoco.rollout; throws with Python's last error line on failure. */
export function runNative(python: string, characters: NativeCharacter[], reps: number, warmupSeconds: number): NativeResult {
  const dir = mkdtempSync(join(tmpdir(), 'evogait-bench-'));
  try {
    const manifest = {
      reps,
      warmup_seconds: warmupSeconds,
      characters: characters.map((c) => ({
        id: c.id,
        model: c.model,
        nu: c.nu,
        sequences: c.sequences.map((s, i) => {
          const file = join(dir, `${c.id}-${i}.f64`);
          writeFileSync(file, new Uint8Array(s.ctrl.buffer, s.ctrl.byteOffset, s.ctrl.byteLength));
          return { name: s.name, file, steps: s.steps, passes: s.passes };
        }),
      })),
    };
    const path = join(dir, 'manifest.json');
    writeFileSync(path, JSON.stringify(manifest));
    const r = run(python, [join(benchDir, 'native.py'), path], 1_800_000);
    if (!r.ok) throw new Error(`bench/native.py failed: ${r.why}`);
    return JSON.parse(r.out) as NativeResult;
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
