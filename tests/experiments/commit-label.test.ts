/**
 * The label of a table run. A second invocation in the same clone sees the first one's
 * rewritten plot, a tracked file: that must not mark its runs as made from uncommitted changes,
 * while an edit to the code that makes them must.
 */
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { commitLabel } from '../../experiments/commit-label.ts';

let repo: string;
let head: string;
const git = (...args: string[]) => execFileSync('git', args, { cwd: repo, encoding: 'utf8' }).trim();
const write = (file: string, text: string) => writeFileSync(join(repo, file), text);

beforeAll(() => {
  repo = mkdtempSync(join(tmpdir(), 'evogait-label-'));
  git('init', '-q');
  mkdirSync(join(repo, 'experiments/results/plots'), { recursive: true });
  mkdirSync(join(repo, 'docs'));
  write('docs/NOTES.md', 'notes\n');
  write('run-one.ts', 'export const code = 1;\n');
  write('EXPERIMENTS.md', 'table\n');
  write('experiments/results/plots/monoped.svg', '<svg/>\n');
  git('add', '.');
  git('-c', 'user.name=t', '-c', 'user.email=t@t', 'commit', '-q', '-m', 'first');
  head = git('rev-parse', '--short', 'HEAD');
});
afterAll(() => rmSync(repo, { recursive: true, force: true }));

describe('commitLabel', () => {
  const outputs = ['EXPERIMENTS.md', 'experiments/results'];

  it('names the commit of a clean tree', () => {
    expect(commitLabel(repo, outputs)).toBe(head);
  });

  it("ignores the command's own table and plots, and untracked files", () => {
    write('EXPERIMENTS.md', 'table, rewritten\n');
    write('experiments/results/plots/monoped.svg', '<svg>rewritten</svg>\n');
    write('untracked.txt', 'x\n');
    expect(commitLabel(repo, outputs)).toBe(head);
  });

  it('ignores edits to Markdown anywhere, which cannot change a run', () => {
    write('docs/NOTES.md', 'rewritten\n');
    expect(commitLabel(repo, outputs)).toBe(head);
    git('checkout', '-q', 'docs/NOTES.md');
  });

  it('marks an edit to anything else', () => {
    write('run-one.ts', 'export const code = 2;\n');
    expect(commitLabel(repo, outputs)).toBe(`${head} + uncommitted changes`);
    git('checkout', '-q', 'run-one.ts');
  });

  it('takes outputs outside the repository as no pathspec, and still sees an edit', () => {
    const elsewhere = mkdtempSync(join(tmpdir(), 'evogait-out-'));
    try {
      expect(commitLabel(repo, [join(elsewhere, 'TABLE.md'), elsewhere])).toBe(`${head} + uncommitted changes`); // the rewritten table and plot above
      git('checkout', '-q', '.');
      expect(commitLabel(repo, [join(elsewhere, 'TABLE.md'), elsewhere])).toBe(head);
    } finally {
      rmSync(elsewhere, { recursive: true, force: true });
    }
  });

  it("says 'unknown' outside git", () => {
    const bare = mkdtempSync(join(tmpdir(), 'evogait-nogit-'));
    try {
      expect(commitLabel(bare, outputs)).toBe('unknown');
    } finally {
      rmSync(bare, { recursive: true, force: true });
    }
  });
});
