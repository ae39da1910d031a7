/**
 * The commit a table run is labelled with: HEAD's short hash, with " + uncommitted changes"
 * when a tracked file that could change the runs differs from it. Markdown cannot, so an edit
 * to the notes beside a run (EXPERIMENTS.md, a README) leaves the label clean.
 */
import { execFileSync } from 'node:child_process';
import path from 'node:path';

/**
 * `outputs` are this command's own table, plots and runs: written by an earlier invocation (the
 * plots are tracked files), they are no change to what makes the runs. Only those inside `cwd`
 * are left out, since git refuses a pathspec outside the repository. 'unknown' outside git.
 */
export function commitLabel(cwd: string, outputs: readonly string[]): string {
  try {
    const git = (args: string[]) => execFileSync('git', args, { cwd, encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim();
    const head = git(['rev-parse', '--short', 'HEAD']);
    const inside = outputs.map((p) => path.relative(cwd, path.resolve(cwd, p))).filter((p) => p && !p.startsWith('..') && !path.isAbsolute(p));
    const dirty = git(['status', '--porcelain', '--untracked-files=no', '--', '.', ':!*.md', ...inside.map((p) => `:!${p}`)]) !== '';
    return dirty ? `${head} + uncommitted changes` : head;
  } catch {
    return 'unknown';
  }
}
