/**
 * `evogait replay … --export` and `evogait export`: the command writes the motion in the format
 * its extension names, and refuses another extension or frame rate with a one-line reason and
 * exit code 2.
 */
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import validator from 'gltf-validator';
import { describe, expect, it } from 'vitest';

const root = new URL('../..', import.meta.url).pathname;
const dir = mkdtempSync(join(tmpdir(), 'evogait-export-'));
const run = join(root, 'tests/fixtures/run-monoped.json');

function evogait(...args: string[]) {
  const r = spawnSync(process.execPath, ['--import', 'tsx', 'src/cli/main.ts', ...args], { cwd: root, encoding: 'utf8', timeout: 120_000 });
  return { code: r.status, out: r.stdout, err: r.stderr };
}

describe('evogait replay --export', () => {
  it('writes a valid .glb and a .bvh of the replay, at the frame rate asked for', async () => {
    const glb = join(dir, 'motion.glb');
    const r = evogait('replay', run, '--export', glb);
    expect(r.code, r.err).toBe(0);
    // The fixture's episode lasts 1 s at 100 steps/s: 60 fps asks for 2 steps per frame.
    expect(r.out).toMatch(/wrote .*motion\.glb \(51 frames at 50 fps, \d+ bytes\)/);
    const bytes = new Uint8Array(readFileSync(glb));
    expect(new TextDecoder().decode(bytes.subarray(0, 4))).toBe('glTF');
    expect((await validator.validateBytes(bytes)).issues.numErrors).toBe(0);

    const bvh = join(dir, 'motion.bvh');
    const b = evogait('replay', run, '--export', bvh, '--fps', '100');
    expect(b.code, b.err).toBe(0);
    expect(b.out).toMatch(/wrote .*motion\.bvh \(101 frames at 100 fps/);
    const text = readFileSync(bvh, 'utf8');
    expect(text).toMatch(/^HIERARCHY\nROOT head\n/);
    expect(text).toContain('MOTION\nFrames: 101\nFrame Time: 0.010000\n');
  });

  it('refuses an unknown extension or frame rate before replaying, with one line and exit code 2', () => {
    for (const [args, why] of [
      [['--export', join(dir, 'motion.fbx')], 'error: cannot export motion as .fbx: give a file ending in .glb or .bvh'],
      [['--export', join(dir, 'motion')], 'has no extension: give a file ending in .glb or .bvh'],
      [['--export', join(dir, 'motion.bvh'), '--fps', '0'], 'error: --fps must be a number from 1 to 1000; got "0"'],
      [['--export', join(dir, 'motion.bvh'), '--fps', 'abc'], 'error: --fps must be a number from 1 to 1000; got "abc"'],
      [['--export', join(dir, 'motion.bvh'), '--fps', '1e-300'], 'error: --fps must be a number from 1 to 1000; got "1e-300"'],
      [['--export', join(dir, 'motion.bvh'), '--fps', '0x1e'], 'error: --fps must be a number from 1 to 1000; got "0x1e"'],
    ] as const) {
      const r = evogait('replay', run, ...args);
      expect(r.code, args.join(' ')).toBe(2);
      expect(r.err.trim().split('\n')).toHaveLength(1);
      expect(r.err).toContain(why);
      expect(r.out).toBe('');
    }
    expect(existsSync(join(dir, 'motion.fbx'))).toBe(false);
  });
});

describe('evogait export', () => {
  it('writes the motion replay --export writes, byte for byte', () => {
    const viaReplay = join(dir, 'replay.bvh');
    const viaExport = join(dir, 'export.bvh');
    expect(evogait('replay', run, '--export', viaReplay, '--fps', '25').code).toBe(0);
    const r = evogait('export', run, viaExport, '--fps', '25');
    expect(r.code, r.err).toBe(0);
    expect(r.out).toMatch(/wrote .*export\.bvh \(26 frames at 25 fps/);
    expect(readFileSync(viaExport, 'utf8')).toBe(readFileSync(viaReplay, 'utf8'));
  });

  it('leaves the file that was there, and no piece of the new one, when writing fails', () => {
    const glb = join(dir, 'kept.glb');
    writeFileSync(glb, 'an earlier export');
    // A file-size limit far below the motion's size: the write fails with EFBIG.
    const r = spawnSync('bash', ['-c', `ulimit -f 8; exec "${process.execPath}" --import tsx src/cli/main.ts export "${run}" "${glb}"`], { cwd: root, encoding: 'utf8', timeout: 120_000 });
    expect(r.status, r.stderr).not.toBe(0);
    expect(r.stderr).toMatch(/EFBIG|too large/);
    expect(readFileSync(glb, 'utf8')).toBe('an earlier export');
    expect(existsSync(`${glb}.tmp`)).toBe(false);
  });

  it('refuses a file of another kind with one line and exit code 2, and a missing file name as a usage error', () => {
    const fbx = evogait('export', run, join(dir, 'export.fbx'));
    expect(fbx.code).toBe(2);
    expect(fbx.err.trim().split('\n')).toHaveLength(1);
    expect(fbx.err).toContain('give a file ending in .glb or .bvh');
    expect(existsSync(join(dir, 'export.fbx'))).toBe(false);
    const none = evogait('export', run);
    expect(none.code).not.toBe(0);
    expect(none.err).toContain("missing required argument 'file'");
  });
});
