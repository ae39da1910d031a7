import { lstatSync, mkdirSync, mkdtempSync, readFileSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { outputProblem, writeReplacing } from '../../src/cli/output-path.ts';

describe('writeReplacing', () => {
  it('through a symbolic link replaces the file it points to, and the link stays', () => {
    const dir = mkdtempSync(join(tmpdir(), 'evogait-link-'));
    const target = join(dir, 'kept.json');
    const link = join(dir, 'link.json');
    writeFileSync(target, 'old');
    symlinkSync(target, link);
    expect(outputProblem('--out', link, true)).toBeUndefined();
    writeReplacing(link, 'new');
    expect(lstatSync(link).isSymbolicLink()).toBe(true);
    expect(readFileSync(target, 'utf8')).toBe('new');
  });

  it('through a link to a file not made yet writes that file, and the link stays', () => {
    const dir = mkdtempSync(join(tmpdir(), 'evogait-link-'));
    mkdirSync(join(dir, 'runs'));
    const link = join(dir, 'link.json');
    symlinkSync('runs/first.json', link);
    expect(outputProblem('--out', link, false)).toBeUndefined();
    writeReplacing(link, 'new');
    expect(lstatSync(link).isSymbolicLink()).toBe(true);
    expect(readFileSync(join(dir, 'runs', 'first.json'), 'utf8')).toBe('new');
  });

  it('refuses where its temporary file would go is taken by a folder', () => {
    const dir = mkdtempSync(join(tmpdir(), 'evogait-tmp-'));
    mkdirSync(join(dir, 'run.json.tmp'));
    expect(outputProblem('--out', join(dir, 'run.json'), false)).toMatch(/run\.json\.tmp, where it is written first, is not a regular file/);
  });
});
