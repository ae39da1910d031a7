/**
 * A smoke run of `npm run experiments` in --quick mode, on one character, two variants and one
 * seed: it writes the table, the plots and each run's record and run file, and a second
 * invocation keeps every run whose settings are unchanged and recomputes one whose are not, or
 * whose best no longer replays as recorded, or whose first generations no longer evolve as recorded. The full table is made over several sessions on
 * that reuse, so it must not keep a stale run.
 */
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { characterIds, characters } from '../../src/characters/registry.ts';
import { parseRunFile } from '../../src/evaluate/run-file.ts';

const root = new URL('../..', import.meta.url).pathname;
const out = mkdtempSync(join(tmpdir(), 'evogait-experiments-'));
const table = join(out, 'TABLE.md');
const runs = join(out, 'runs');

function experiments(...extra: string[]): string {
  const run = spawnSync(
    process.execPath,
    ['--import', 'tsx', 'experiments/run.ts', '--quick', '--characters', 'monoped', '--variants', 'default,cpg0', '--seeds', '1', '--out', out, '--table', table, ...extra],
    { cwd: root, encoding: 'utf8', timeout: 240_000 },
  );
  expect(run.status, run.stderr).toBe(0);
  return run.stdout;
}

let first: string;
beforeAll(() => {
  first = experiments();
}, 250_000);

describe('npm run experiments --quick', () => {
  it('writes the table with a row per variant, the plot, and every run', () => {
    expect(first).toContain('[1/2] monoped × default, seed 1 …');
    expect(first).toContain('[2/2] monoped × cpg0, seed 1 …');
    const text = readFileSync(table, 'utf8');
    expect(text).toContain('2 of 2 runs computed in this invocation');
    expect(text).toMatch(/The runs were made at commit [^,]+ \(2 runs\)\./);
    expect(text).toMatch(/\| monoped \| the preset \(default\): center-crossing init, reflexes, CPG 3.*\|/);
    expect(text).toMatch(/\| monoped \| CPG 0 \(reflexes only\).*\|/);
    // Each run's gait, by the footfall of its best (one foot: a hop, or none without rhythm), its duty factor and flight.
    expect(text).toMatch(/^\| monoped \| default \| 1 \|(?: [^|]+ \|){7} (?:hop|none) \((?:0\.\d\d|1\.00|–); (?:0\.\d\d|1\.00|–)\) \|/m);
    expect(readFileSync(join(out, 'plots', 'monoped.svg'), 'utf8')).toMatch(/^<svg[\s\S]*<\/svg>\s*$/);
    for (const variant of ['default', 'cpg0']) {
      const record = JSON.parse(readFileSync(join(runs, `monoped-${variant}-seed1.json`), 'utf8'));
      expect(record.plan).toMatchObject({ character: 'monoped', variant, seed: 1 });
      expect(record.model).toBe(characters.monoped.modelFingerprint);
      // The run file replays; it is committed for the full table, so it leaves out the strategy state.
      const file = parseRunFile(readFileSync(join(runs, `monoped-${variant}-seed1.run.json`), 'utf8'), characterIds);
      expect(file.ok, file.ok ? '' : file.error).toBe(true);
      if (file.ok) expect(file.value.state).toBeUndefined();
    }
  });

  it('keeps the runs whose settings are unchanged, and recomputes one whose are not', () => {
    const path = join(runs, 'monoped-cpg0-seed1.json');
    const record = JSON.parse(readFileSync(path, 'utf8'));
    const fitness = record.final.fitness;
    record.settings.fitness.eta *= 2;
    writeFileSync(path, JSON.stringify(record));
    // A kept run keeps the commit it was made at, and the table says so. It was made before
    // settings added since (its record lacks them): they are at their defaults, so it is kept.
    const keptPath = join(runs, 'monoped-default-seed1.json');
    const kept = JSON.parse(readFileSync(keptPath, 'utf8'));
    delete kept.settings.controller.mirror;
    delete kept.settings.evolution.trialPairs;
    delete kept.settings.fitness.symmetry;
    // Made on an earlier version of the model that steps the same (model-equivalence.test.ts).
    const model = characters.monoped.equivalentFingerprints?.[0];
    expect(model).toMatch(/^[0-9a-f]{8}$/);
    writeFileSync(keptPath, JSON.stringify({ ...kept, commit: 'feedbee', model }));

    const second = experiments();
    expect(second).toContain('[1/2] monoped × default, seed 1: kept from');
    expect(second).toContain('[2/2] monoped × cpg0, seed 1 …');
    const text = readFileSync(table, 'utf8');
    expect(text).toContain('1 of 2 runs computed in this invocation');
    const now = JSON.parse(readFileSync(path, 'utf8')).commit;
    expect(now).not.toBe('feedbee');
    expect(text).toContain(`The runs were made at commits feedbee (1 run), ${now} (1 run).`);
    expect(text).toMatch(/\| monoped \| default \| 1 \|.*\| feedbee \|$/m);
    // Deterministic: the recomputed run is the first one again.
    expect(JSON.parse(readFileSync(path, 'utf8')).final.fitness).toBe(fitness);
    expect(existsSync(join(runs, 'monoped-default-seed1.run.json'))).toBe(true);
  }, 250_000);

  it('keeps no run whose best replays differently today (as after a change to the episode code)', () => {
    const path = join(runs, 'monoped-cpg0-seed1.json');
    const original = readFileSync(path, 'utf8');
    const record = JSON.parse(original);
    // What a changed episode or fitness code would do to the verdict, without changing the code.
    record.final.distance += 0.125;
    writeFileSync(path, JSON.stringify(record));
    const output = experiments('--kept-only');
    expect(output).toContain('[1/2] monoped × default, seed 1: kept from');
    expect(output).toMatch(/\[2\/2\] monoped × cpg0, seed 1: not kept: its best replays differently today \(distance [\d.]+ m, recorded [\d.]+ m;/);
    expect(readFileSync(table, 'utf8')).toContain('1 of 2 runs made so far');
    writeFileSync(path, original);
    expect(experiments('--kept-only')).toContain('[2/2] monoped × cpg0, seed 1: kept from');
  }, 60_000);

  it('keeps no run made on another model', () => {
    const path = join(runs, 'monoped-cpg0-seed1.json');
    const original = readFileSync(path, 'utf8');
    writeFileSync(path, JSON.stringify({ ...JSON.parse(original), model: '0badcafe' }));
    const output = experiments('--kept-only');
    expect(output).toContain('[1/2] monoped × default, seed 1: kept from');
    expect(output).not.toContain('[2/2] monoped × cpg0, seed 1: kept from');
    expect(readFileSync(table, 'utf8')).toContain('1 of 2 runs made so far');
    writeFileSync(path, original);
  }, 60_000);

  it('keeps no run whose first generations evolve differently today (as after a change to the strategy code)', () => {
    const path = join(runs, 'monoped-cpg0-seed1.json');
    const original = readFileSync(path, 'utf8');
    const record = JSON.parse(original);
    // What a changed strategy would do to the scores (its best still replays as recorded).
    record.history[1].mean += 2 ** -20;
    writeFileSync(path, JSON.stringify(record));
    const output = experiments('--kept-only');
    expect(output).toContain('[1/2] monoped × default, seed 1: kept from');
    expect(output).toMatch(/\[2\/2\] monoped × cpg0, seed 1: not kept: its generation 1 evolves differently today \(best [-\d.e]+, mean [-\d.e]+, σ [\d.e-]+; recorded /);
    writeFileSync(path, original);
    expect(experiments('--kept-only')).toContain('[2/2] monoped × cpg0, seed 1: kept from');
  }, 60_000);

  it('with --kept-only computes none, and tables the runs made so far with those still to make', () => {
    rmSync(join(runs, 'monoped-cpg0-seed1.json'));
    const output = experiments('--kept-only');
    expect(output).toContain('[1/2] monoped × default, seed 1: kept from');
    expect(output).not.toContain('…');
    expect(existsSync(join(runs, 'monoped-cpg0-seed1.json'))).toBe(false);
    const text = readFileSync(table, 'utf8');
    expect(text).toContain('1 of 2 runs made so far, kept from earlier invocations with identical settings and models, their bests replaying and their first generations evolving again as recorded; none computed in this one. Not yet made, 1 run: monoped × cpg0 (seed 1).');
    // Its one run, succeeded or not (0/1, 1/1).
    expect(text).toMatch(/\| monoped \| the preset \(default\): center-crossing init, reflexes, CPG 3[^|]*\| [01]\/1 \|/);
    expect(text).not.toMatch(/\| monoped \| CPG 0/);
  }, 60_000);
});
