/** Independent starts: several initial populations evolved a while each, the best kept. */
import { describe, expect, it } from 'vitest';
import { nodeCharacterSource } from '../../src/characters/model-xml-node.ts';
import { characterIds, getCharacter } from '../../src/characters/registry.ts';
import { EvolutionRun, continueRun, evolve, initialPopulation, type Progress } from '../../src/evaluate/evolution.ts';
import { InlineEvaluator } from '../../src/evaluate/inline.ts';
import { parseRunFile } from '../../src/evaluate/run-file.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { failingEvaluator } from '../fixtures/failing-evaluator.ts';
import { evolvedAlike } from '../fixtures/evolved-alike.ts';
import { throughRunFile } from '../fixtures/resume.ts';
import { testSettings } from '../fixtures/settings.ts';
import { runAround } from '../../src/ui/seeded.ts';

const MU = 6;

function multiStart(generations = 4) {
  const s = testSettings('monoped', { seed: 2, population: MU, generations, seconds: 1 });
  s.evolution.starts = 3;
  s.evolution.startsGenerations = 2;
  return s;
}

describe('independent starts', () => {
  it('evolves each start for startsGenerations, keeps the best leader, and counts every evaluation; alike with workers', async () => {
    const spec = getCharacter('monoped');
    const inline = new InlineEvaluator(await loadMujoco(), nodeCharacterSource);
    const a = await evolvedAlike(multiStart());
    const reported: { start?: number; generation: number }[] = [];
    const again = await evolve(multiStart(), spec, inline, { onGeneration: (p: Progress) => reported.push({ start: p.start, generation: p.generation }) });
    expect(again.state).toEqual(a.state);

    // Each start reports generations 0 to 2, then the kept one goes on to 4.
    expect(reported.filter((r) => r.start !== undefined)).toEqual([0, 1, 2].flatMap((start) => [0, 1, 2].map((generation) => ({ start, generation }))));
    expect(reported.filter((r) => r.start === undefined).map((r) => r.generation)).toEqual([2, 3, 4]);
    // 3 starts × (μ initial + 2 × μ offspring), then 2 more generations of the kept one.
    expect(a.stats.evaluations).toBe(3 * (MU + 2 * MU) + 2 * MU);
    expect(a.history.map((h) => h.generation)).toEqual([0, 1, 2, 3, 4]);

    const { best, chosen } = a.starts!;
    expect(best).toHaveLength(3);
    expect(new Set(best).size).toBe(3); // the starts differ
    expect(best[chosen]).toBe(Math.max(...best));
    expect(chosen).not.toBe(0); // with this seed a later start wins: the run goes on from it
    expect((await EvolutionRun.start(multiStart(), spec, inline)).startIndex).toBe(chosen);
    expect(a.history[2].best).toBe(best[chosen]);

    // Start 0 is the plain run: a single start for 2 generations ends where start 0 did.
    const single = testSettings('monoped', { seed: 2, population: MU, generations: 2, seconds: 1 });
    const plain = await evolve(single, spec, inline);
    expect(plain.starts).toBeUndefined();
    expect(plain.best.fitness).toBe(best[0]);
    // The history is the kept start's from generation 0, not start 0's.
    expect(a.history[0]).not.toEqual(plain.history[0]);
    // The other starts begin from populations of their own.
    const run = await EvolutionRun.start(single, spec, inline);
    expect(initialPopulation(single, run.shape, run.config, 0)).toEqual(initialPopulation(single, run.shape, run.config));
    expect(initialPopulation(single, run.shape, run.config, 1)[0]).not.toEqual(initialPopulation(single, run.shape, run.config, 0)[0]);
    await inline.close();
  }, 240_000);

  it('goes on from the kept start as that start alone would: when the starts are compared changes only which is kept', async () => {
    // The biped's turn preset compares at generation 120, not 50: its runs that keep the same
    // start at both are the earlier runs, bit for bit (EXPERIMENTS.md, sessions 42–43).
    const spec = getCharacter('monoped');
    const inline = new InlineEvaluator(await loadMujoco(), nodeCharacterSource);
    for (const until of [1, 2, 3]) {
      const s = multiStart(4);
      s.evolution.startsGenerations = until;
      // Disturbed trials from generation 2, a fresh series every 2: as the preset's from 80, every 5.
      Object.assign(s.evolution, { trials: 2, trialsFrom: 2, trialsResample: 2 });
      const run = await evolve(s, spec, inline);
      const alone = await continueRun(await EvolutionRun.begin(s, spec, inline, run.starts!.chosen));
      expect(run.state).toEqual(alone.state);
      expect(run.best).toEqual(alone.best);
      expect(run.history).toEqual(alone.history);
    }
    await inline.close();
  }, 240_000);

  it('saves the starts in the run file, and a resumed run goes on as the straight one', async () => {
    const spec = getCharacter('monoped');
    const inline = new InlineEvaluator(await loadMujoco(), nodeCharacterSource);
    const straight = await evolve(multiStart(4), spec, inline);
    const short = await evolve(multiStart(3), spec, inline);
    const { file, saved } = throughRunFile(short, 4);
    expect(file.starts).toEqual(short.starts);
    const resumed = await continueRun(EvolutionRun.resume(saved, spec, inline));
    await inline.close();
    expect(resumed.state).toEqual(straight.state);
    expect(resumed.best).toEqual(straight.best);
    expect(resumed.starts).toEqual(straight.starts);
    expect(resumed.stats.evaluations).toBe(straight.stats.evaluations);
  }, 240_000);

  it('stops at a generation whose every evaluation failed, without evolving the other starts', async () => {
    const failing = failingEvaluator('a worker could not load MuJoCo');
    const run = await EvolutionRun.start(multiStart(), getCharacter('monoped'), failing);
    expect(failing.batches).toBe(1);
    expect(run.allFailed).toBe(true);
    expect(run.startIndex).toBe(0);
    expect(run.state.generation).toBe(0);
    expect(run.result([]).starts).toBeUndefined();
  });

  it('refuses to resume a run that ended before its starts were compared; "evolve from here" is one start', async () => {
    const spec = getCharacter('monoped');
    const inline = new InlineEvaluator(await loadMujoco(), nodeCharacterSource);
    const early = await evolve(multiStart(1), spec, inline);
    const { saved } = throughRunFile(early, 4);
    expect(() => EvolutionRun.resume(saved, spec, inline)).toThrow(/ended at generation 1, while its 3 independent starts still competed/);
    const around = await runAround(early.best.genome, multiStart(), spec, inline);
    expect(around.state.population[0]).toEqual(early.best.genome);
    expect(around.settings.evolution.starts).toBe(1);
    await inline.close();
  });

  it('stopped within its first start, it writes a run file that reads back, with no starts record (none were compared)', async () => {
    const inline = new InlineEvaluator(await loadMujoco(), nodeCharacterSource);
    const stop = new AbortController();
    const run = await EvolutionRun.start(multiStart(), getCharacter('monoped'), inline, { signal: stop.signal, onGeneration: () => stop.abort() });
    await inline.close();
    expect(run.startIndex).toBe(0);
    const result = run.result([]);
    expect(result.starts).toBeUndefined();
    const { file } = throughRunFile(result, 4); // threw before: "starts must list … at least 2 starts"
    expect(file.best.fitness).toBe(result.best.fitness);
  });

  it('refuses a damaged starts record with a reason', () => {
    const text = (starts: unknown) => parseRunFile(JSON.stringify({ ...baseFile(), starts }), characterIds);
    expect(text({ best: [1, 2], chosen: 1 }).ok).toBe(true);
    expect(text({ best: [1, '-Infinity'], chosen: 0 }).ok).toBe(true);
    for (const bad of [{ best: [1], chosen: 0 }, { best: [1, 'x'], chosen: 0 }, { best: [1, 2], chosen: 2 }, { best: [1, 2], chosen: 0.5 }, 7]) {
      const r = text(bad);
      expect(r.ok).toBe(false);
      if (!r.ok) expect(r.error).toMatch(/starts|kept start/);
    }
  });
});

/** A minimal valid run file (a lone genome). */
function baseFile() {
  const settings = testSettings('monoped');
  return {
    format: 'evogait-run',
    version: 1,
    mujoco: '3.9.0',
    settings,
    seed: settings.seed,
    operators: { stepSizeRule: 'bounded', stepRule: 'touchdown', fallFactor: 1, init: 'center-crossing', restartAfter: 25 },
    history: [{ generation: 0, best: 1, mean: 1, sigma: 0.1 }],
    best: { genome: [0, 1], fitness: 1, terms: {}, url: '' },
    stats: { evaluations: 1, steps: 1, wallSeconds: 1, workers: 0 },
    stopReasons: [],
  };
}
