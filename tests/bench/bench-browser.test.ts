/**
 * A smoke run of `npm run bench:browser` in --quick mode, so that CI runs the second bench
 * command too: Vite builds the bench page, Chromium runs the measurement in a Web Worker, both
 * tables print every column and the results file gets its `browser` section. No timing is
 * asserted (bench.test.ts says why); the native part runs only where the venv already exists.
 */
import { spawnSync, type SpawnSyncReturns } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { table } from './table-text.ts';

const root = new URL('../..', import.meta.url).pathname;
const out = join(mkdtempSync(join(tmpdir(), 'evogait-bench-browser-')), 'results.json');
const character = 'monoped';

let run: SpawnSyncReturns<string>;
beforeAll(() => {
  run = spawnSync(process.execPath, ['--import', 'tsx', 'bench/browser/run.ts', '--quick', '--no-install', '--characters', character, '--out', out], {
    cwd: root,
    encoding: 'utf8',
    timeout: 180_000,
  });
}, 200_000);

/** The one row (the character's) of the table with this header, every cell filled. */
function row(stdout: string, header: string[]): string[] {
  const rows = table(stdout, header);
  expect(rows).toHaveLength(1);
  const cells = rows[0];
  expect(cells, cells.join(' | ')).toHaveLength(header.length);
  expect(cells[0]).toBe(character);
  for (const cell of cells) expect(cell).not.toBe('');
  return cells;
}

describe('npm run bench:browser --quick', () => {
  it('runs to the end in Chromium', () => {
    expect(run.status, run.stderr).toBe(0);
    expect(run.stdout).toMatch(/^chromium \d+\.\d+.* headless, 1 Web Worker$/m);
    expect(run.stdout).toContain('replay bit-exact in Chromium: yes.');
  });

  it('prints every column of both tables', () => {
    row(run.stdout, ['character', 'bare Chromium', 'bare Node', 'C/N', 'full-length Chromium', 'full-length Node', 'C/N', 'episodes/s Chromium', 'episodes/s Node', 'C/N']);
    const targets = row(run.stdout, ['character', 'full ÷ bare', 'overhead µs/step', 'of it, eligibility test', 'bare WASM/native', 'per core ÷ native', 'WASM heap']);
    expect(targets[1]).toMatch(/[✓✗] \(≥ 0\.95\) \[.+–.+\]$/);
    expect(targets[6]).toMatch(/MiB$/);
  });

  it('writes its section of the results file', () => {
    const doc = JSON.parse(readFileSync(out, 'utf8'));
    expect(doc.format).toBe('evogait-bench');
    const b = doc.browser;
    expect(b.chromium.version).toMatch(/^\d+\./);
    expect(b.chromium.userAgent).toMatch(/Chrome/);
    const c = b.characters[character];
    expect(c.chromium.replay.bitExact).toBe(true);
    for (const v of [c.chromium.fullOverBare, c.chromium.overhead.usPerStepVsReplay, c.chromium.overhead.eligibilityUsPerStep, c.chromiumOverNode.bare, c.chromiumOverNode.full]) expect(Number.isFinite(v)).toBe(true);
    expect(c.chromium.full.stepsPerSecond.n).toBe(b.config.reps);
    expect(b.targets.map((t: { character: string }) => t.character)).toEqual([character]);
    if (b.native.ok) expect(Number.isFinite(c.chromiumOverNative.full)).toBe(true);
    else expect(b.native.reason).toMatch(/\S/);
  });
});
