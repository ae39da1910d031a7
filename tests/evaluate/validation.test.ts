import { afterAll, describe, expect, it } from 'vitest';
import { createCharacterSim, nodeCharacterSource } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { continueRun, evolve, EvolutionRun } from '../../src/evaluate/evolution.ts';
import { InlineEvaluator } from '../../src/evaluate/inline.ts';
import { NodeWorkerPool } from '../../src/evaluate/node-pool.ts';
import { parseRunFile, stringifyRunFile, toRunFile } from '../../src/evaluate/run-file.ts';
import { characterIds } from '../../src/characters/registry.ts';
import { assessmentStart } from '../../src/sim/assess.ts';
import { EpisodeRunner } from '../../src/sim/episode.ts';
import type { Sim } from '../../src/sim/sim.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import type { Settings } from '../../src/core/settings.ts';
import { throughRunFile } from '../fixtures/resume.ts';
import { testSettings } from '../fixtures/settings.ts';

const sims: Sim[] = [];
afterAll(() => sims.forEach((s) => s.dispose()));

/** Fresh disturbed starts every generation, so every generation ends a series and leaves a leader. */
function validated(generations = 4): Settings {
  const s = testSettings('monoped', { seed: 5, population: 6, generations, seconds: 1 });
  s.evolution.trials = 2;
  s.evolution.trialsResample = 1;
  s.evolution.validationTrials = 3;
  return s;
}

describe('the final pick among the series leaders', () => {
  it('scores every leader on held-out starts and keeps the best, alike with workers and resumed', async () => {
    const mj = await loadMujoco();
    const spec = getCharacter('monoped');
    const inline = new InlineEvaluator(mj, nodeCharacterSource);
    const a = await evolve(validated(), spec, inline);
    const pool = new NodeWorkerPool({ workers: 2 });
    const b = await evolve(validated(), spec, pool);
    await pool.close();
    expect(b.best).toEqual(a.best);
    expect(b.validation).toEqual(a.validation);
    expect(b.hallOfFame).toEqual(a.hallOfFame);

    // Leaders of the series that ended at generations 0 … 3, no genome twice, and the last leader.
    const v = a.validation!;
    expect(v.trials).toBe(3);
    expect(a.hallOfFame.length).toBeGreaterThan(0);
    for (const c of a.hallOfFame) expect(c.generation).toBeLessThan(4);
    const genomes = [...a.hallOfFame.map((c) => c.genome), ...(v.candidates.length > a.hallOfFame.length ? [a.leader!.genome] : [])];
    expect(genomes).toHaveLength(v.candidates.length);
    expect(new Set(genomes.map((g) => g.join())).size).toBe(genomes.length);
    expect(genomes.some((g) => g.join() === a.leader!.genome.join())).toBe(true);

    // Each candidate's score is its mean over the nominal and the 3 held-out starts; the best is kept.
    const sim = createCharacterSim(mj, spec);
    sims.push(sim);
    const runner = new EpisodeRunner(sim, spec, { ...validated(), evolution: { ...validated().evolution, trials: 4 } });
    genomes.forEach((g, i) => expect(runner.evaluate(g, 0, 'validation').fitness).toBe(v.candidates[i].validation));
    const top = Math.max(...v.candidates.map((c) => c.validation));
    expect(v.candidates[v.chosen].validation).toBe(top);
    expect(a.best.genome).toEqual(genomes[v.chosen]);
    expect(a.best.fitness).toBe(top);
    expect(a.leader!.fitness).toBe(a.history[a.history.length - 1].best);

    // Held out: neither a training series nor the assessment's starts.
    const held = runner.trialStartsOf('validation');
    expect(held).toHaveLength(3);
    for (const series of [0, 1, 4]) expect(runner.trialStartsOf(series)[0]).not.toEqual(held[0]);
    expect(assessmentStart(runner, validated().seed, 0)).not.toEqual(held[0]);

    // Stopped at generation 2, saved, read back and resumed: the same pick, from the leader, not the pick.
    const short = await evolve(validated(2), spec, inline);
    const { saved } = throughRunFile(short, 4);
    expect(saved.best.genome).toEqual(short.leader?.genome ?? short.best.genome);
    const resumed = await continueRun(EvolutionRun.resume(saved, spec, inline));
    await inline.close();
    expect(resumed.best).toEqual(a.best);
    expect(resumed.validation).toEqual(a.validation);
    expect(resumed.state).toEqual(a.state);
  }, 240_000);

  it('keeps no leaders and picks nothing without a validation', async () => {
    const mj = await loadMujoco();
    const s = validated();
    s.evolution.validationTrials = 0;
    const inline = new InlineEvaluator(mj, nodeCharacterSource);
    const r = await evolve(s, getCharacter('monoped'), inline);
    await inline.close();
    expect(r.hallOfFame).toEqual([]);
    expect(r.validation).toBeUndefined();
    expect(r.leader).toBeUndefined();
    expect(r.best.fitness).toBe(r.history[r.history.length - 1].best);
  }, 120_000);

  it('refuses a run file whose hall of fame or validation is damaged, saying where', async () => {
    const mj = await loadMujoco();
    const inline = new InlineEvaluator(mj, nodeCharacterSource);
    const r = await evolve(validated(1), getCharacter('monoped'), inline);
    await inline.close();
    const file = JSON.parse(stringifyRunFile(toRunFile(r, 0)));
    expect(file.hallOfFame.length).toBeGreaterThan(0);
    file.hallOfFame[0].genome = file.hallOfFame[0].genome.slice(1);
    const parsed = parseRunFile(JSON.stringify(file), characterIds);
    expect(parsed.ok).toBe(false);
    if (!parsed.ok) expect(parsed.error).toMatch(/entry 0 of the run file's hall of fame .* genome of \d+ numbers within a float32/);
    file.hallOfFame = 'none';
    const again = parseRunFile(JSON.stringify(file), characterIds);
    expect(again.ok).toBe(false);
    if (!again.ok) expect(again.error).toBe('the hall of fame of the run file must be a list');

    const intact = JSON.parse(stringifyRunFile(toRunFile(r, 0)));
    const read = parseRunFile(JSON.stringify(intact), characterIds);
    expect(read.ok && read.value.validation).toEqual(r.validation);
    const damaged = (change: (v: Record<string, unknown>) => void): string => {
      const f = structuredClone(intact);
      change(f.validation);
      const p = parseRunFile(JSON.stringify(f), characterIds);
      return p.ok ? 'accepted' : p.error;
    };
    expect(damaged((v) => (v.chosen = (v.candidates as unknown[]).length))).toMatch(/^the run file's validation must name its pick as a candidate's index, 0 to \d+$/);
    expect(damaged((v) => ((v.candidates as Record<string, unknown>[])[0].validation = 'high'))).toBe("candidate 0 of the run file's validation must hold the numbers generation, fitness and validation");
    expect(damaged((v) => (v.trials = 0))).toBe("the run file's validation must give its held-out trials as a whole number ≥ 1");
    expect(damaged((v) => (v.candidates = []))).toBe("the run file's validation must list its candidates");
  }, 120_000);
});
