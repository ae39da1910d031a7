import { lstatSync, mkdtempSync, readFileSync, symlinkSync, writeFileSync } from 'node:fs';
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
});
