/**
 * Run files as the page reads and writes them: the CLI's file loads, a file whose genome or
 * strategy state does not fit its settings is refused with the reason, and a genome saved by
 * the page is a run file the CLI replays to the same fitness.
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { fileNameOf, genomeFileText, readRunFile } from '../../src/ui/run-files.ts';

const root = new URL('../..', import.meta.url).pathname;
const fixture = readFileSync(new URL('../fixtures/run-monoped.json', import.meta.url), 'utf8');
/** The fixture as plain JSON, loosely typed, to damage in the ways a test needs. */
interface RunJson {
  settings: { character: string; controller: { neurons: number }; evolution: { populationSize: number } };
  history: { generation: number }[];
  best: { genome: number[]; fitness: number; url: string };
  state: { generation: number; population: number[][]; stepSize: number; bestGenome: number[] | null };
  stats?: unknown;
}
const json = JSON.parse(fixture) as RunJson;

function variant(change: (run: RunJson) => void): string {
  const copy = structuredClone(json);
  change(copy);
  return JSON.stringify(copy);
}

describe('reading run files in the page', () => {
  it('loads the CLI run file, with the state to resume from', () => {
    const r = readRunFile(fixture);
    if (!r.ok) throw new Error(r.error);
    expect(r.value.summary).toEqual({ character: 'monoped', command: 'forward', seed: 1, generation: json.history.at(-1)!.generation, fitness: json.best.fitness, resumable: true });
    expect(Array.from(r.value.best.genome)).toEqual(json.best.genome);
    expect(r.value.resume?.state.population).toHaveLength(json.settings.evolution.populationSize);
    expect(r.value.resume?.state.generation).toBe(json.state.generation);
  });

  it('refuses a file whose genome or strategy state does not fit its settings, saying why', () => {
    const cases: [string, RegExp][] = [
      [variant((r) => r.best.genome.pop()), /^its best genome does not fit the monoped: the genome has 56 genes; this character with 3 CPG neurons needs 57$/],
      [variant((r) => (r.settings.controller.neurons = 2)), /^its best genome does not fit the monoped: the genome has 57 genes; this character with 2 CPG neurons needs \d+$/],
      [variant((r) => (r.settings.evolution.populationSize = 7)), /^its strategy state holds 6 genomes; its settings make a population of 7$/],
      [variant((r) => r.state.population[2].push(0)), /^genome 2 of its strategy state does not fit the monoped: the genome has 58 genes/],
      [variant((r) => (r.state.population[4][0] = 1e6)), /^genome 4 of its strategy state does not fit the monoped: gene 0 \(1000000\) lies outside its range/],
      [variant((r) => delete r.stats), /^its stats must hold the numbers evaluations, steps and wallSeconds$/],
      [variant((r) => (r.settings.character = 'dragon')), /^bad settings in the run file: .*dragon/],
      [variant((r) => r.state.bestGenome!.pop()), /^the best genome of its strategy state does not fit the monoped: the genome has 56 genes/],
      [variant((r) => (r.state.generation = 1e12)), /^its strategy state is at generation 1000000000000, its history at \d+$/],
      [variant((r) => (r.state.stepSize = -1)), /^its strategy state's step size σ = -1 lies outside \[0\.05, 1\]$/],
      ['[1, 2, 3]', /^a run file holds a JSON object$/],
      ['{"a": 1}', /^not an evogait run file \(it has no format, expected "evogait-run"\)$/],
    ];
    for (const [text, why] of cases) {
      const r = readRunFile(text);
      expect(r.ok ? 'accepted' : r.error).toMatch(why);
    }
  });

  it('a lone genome is a run file without state that the CLI replays to the same fitness', () => {
    const loaded = readRunFile(fixture);
    if (!loaded.ok) throw new Error(loaded.error);
    const text = genomeFileText(loaded.value.settings, loaded.value.best, loaded.value.file.history);
    const back = readRunFile(text);
    if (!back.ok) throw new Error(back.error);
    expect(back.value.resume).toBeUndefined();
    expect(back.value.summary.resumable).toBe(false);
    expect(back.value.settings).toEqual(loaded.value.settings);
    expect(back.value.best.genome).toEqual(loaded.value.best.genome);
    expect(back.value.file.best.url).toMatch(/^#genome=[A-Za-z0-9_-]+$/);

    const path = join(mkdtempSync(join(tmpdir(), 'evogait-genome-')), 'genome.json');
    writeFileSync(path, text);
    const r = spawnSync(process.execPath, ['--import', 'tsx', 'src/cli/main.ts', 'replay', path], { cwd: root, encoding: 'utf8', timeout: 120_000 });
    expect(r.status, r.stderr).toBe(0);
    expect(r.stdout).toMatch(new RegExp(`fitness Z\\s+${json.best.fitness.toFixed(4)}`));
  });

  it('names exported files safely', () => {
    expect(fileNameOf('monoped-forward-seed1')).toBe('monoped-forward-seed1.json');
    expect(fileNameOf('../../etc/passwd')).toBe('etc_passwd.json');
    expect(fileNameOf('<img src=x onerror=alert(1)>')).toBe('img_src_x_onerror_alert_1_.json');
    expect(fileNameOf('')).toBe('evogait-run.json');
  });
});
