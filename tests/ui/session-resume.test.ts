/**
 * The page's session saved and resumed, without a browser: a run written as a run file after
 * generation 1 and resumed in a new session ends at generation 3 exactly as the uninterrupted
 * run does; and a resumed run, which has no recorded terms yet, or one whose fitness is the mean
 * of disturbed trials, re-evaluates on a change of s_max rather than re-scoring from terms.
 */
import { describe, expect, it } from 'vitest';
import { nodeCharacterSource } from '../../src/characters/model-xml-node.ts';
import { DEFAULT_SETTINGS, cloneSettings, type Settings } from '../../src/core/settings.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { evolve } from '../../src/evaluate/evolution.ts';
import { InlineEvaluator } from '../../src/evaluate/inline.ts';
import { stringifyRunFile, toRunFile } from '../../src/evaluate/run-file.ts';
import { readRunFile } from '../../src/ui/run-files.ts';
import { EvolutionSession } from '../../src/ui/session.ts';
import { initialState, type AppState } from '../../src/ui/state.ts';
import { createStore, type Store } from '../../src/ui/store.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { step } from './session-step.ts';

function settings(): Settings {
  const s = cloneSettings(DEFAULT_SETTINGS);
  s.evolution.populationSize = 4;
  s.episode.seconds = 0.5;
  return s;
}

async function session(): Promise<{ session: EvolutionSession; store: Store<AppState> }> {
  const mj = await loadMujoco();
  const store = createStore<AppState>({ ...initialState(settings(), 1), phase: 'idle' });
  return { session: new EvolutionSession({ store, createEvaluator: () => new InlineEvaluator(mj, nodeCharacterSource) }), store };
}

function fileOf(s: EvolutionSession): string {
  return stringifyRunFile(toRunFile(s.snapshot()!, 1));
}

/** What two runs share when they ended the same: everything but the clock. */
function outcome(text: string) {
  const r = readRunFile(text);
  if (!r.ok) throw new Error(r.error);
  const { stats, ...rest } = r.value.file;
  return { ...rest, evaluations: stats.evaluations, steps: stats.steps };
}

describe('saving and resuming the page run', () => {
  it('a run resumed from its run file after generation 1 ends at generation 3 as the uninterrupted one', async () => {
    const straight = await session();
    for (let g = 0; g <= 3; g++) await step(straight.session, straight.store, g);
    const expected = fileOf(straight.session);

    const first = await session();
    await step(first.session, first.store, 0);
    await step(first.session, first.store, 1);
    const saved = readRunFile(fileOf(first.session));
    if (!saved.ok) throw new Error(saved.error);
    await first.session.close();

    const second = await session();
    const run = second.session.resume(saved.value.resume!);
    expect(run.state.generation).toBe(1);
    expect(second.store.get()).toMatchObject({ phase: 'paused', generation: 1, bestSource: 'run' });
    await step(second.session, second.store, 2);
    await step(second.session, second.store, 3);
    expect(outcome(fileOf(second.session))).toEqual(outcome(expected));
    expect(second.store.get().best!.fitness).toBe(straight.store.get().best!.fitness);
    await Promise.all([straight.session.close(), second.session.close()]);
  });

  it('after a resume, a change of s_max re-evaluates the population: it has no recorded terms to re-score', async () => {
    const first = await session();
    await step(first.session, first.store, 0);
    const saved = readRunFile(fileOf(first.session));
    if (!saved.ok) throw new Error(saved.error);
    await first.session.close();

    const { session: s, store } = await session();
    s.resume(saved.value.resume!);
    const note = s.setSetting('max-steps', 1);
    expect(note).toEqual({ ok: true, value: 's_max (step cap) takes effect from the next generation (the population is re-evaluated under it first).' });
    await step(s, store, 1);
    expect(store.get().notice).toContain('Re-evaluated the population under the new s_max (step cap)');
    const snapshot = s.snapshot()!;
    expect(snapshot.settings.fitness.maxSteps).toBe(1);
    expect(Array.from(snapshot.state.fitness).every(Number.isFinite)).toBe(true);
    await s.close();
  });

  it('a change of a controller setting during a run waits for the reset, and says so', async () => {
    const { session: s, store } = await session();
    await step(s, store, 0);
    for (const [name, value] of [['mirror', 'antiphase'], ['reflexes', true], ['turn-input', true]] as const) {
      expect(s.setSetting(name, value)).toEqual({ ok: true, value: `${name} takes effect when the run is reset.` });
    }
    expect(s.snapshot()!.settings.controller).toMatchObject({ mirror: 'none', reflexes: false, turnInput: false });
    await s.close();
  });

  it('with disturbed trials, a change of s_max re-evaluates: the fitness is the trials\' mean, the terms the nominal episode\'s', async () => {
    const { session: s, store } = await session();
    store.set({ settings: { ...settings(), evolution: { ...settings().evolution, trials: 2, trialsFrom: 0 } } });
    await step(s, store, 0);
    expect(s.setSetting('max-steps', 1)).toEqual({ ok: true, value: 's_max (step cap) takes effect from the next generation (the population is re-evaluated under it first).' });
    await step(s, store, 1);
    expect(store.get().notice).toContain('Re-evaluated the population under the new s_max (step cap)');
    expect(Array.from(s.snapshot()!.state.fitness).every(Number.isFinite)).toBe(true);
    await s.close();
  });

  it('a run that stops by its own reasons makes the final pick among its series leaders, as the CLI does', async () => {
    const validated = settings();
    Object.assign(validated.evolution, { trials: 2, trialsResample: 1, validationTrials: 2, maxGenerations: 2 });
    const mj = await loadMujoco();
    const inline = new InlineEvaluator(mj, nodeCharacterSource);
    const cli = await evolve(validated, getCharacter(validated.character), inline);
    await inline.close();
    expect(cli.validation).toBeDefined();

    const { session: s, store } = await session();
    store.set({ settings: validated });
    const paused = new Promise<void>((resolve, reject) => {
      const off = store.subscribe((state) => {
        if (state.error) reject(new Error(state.error));
        if (state.phase === 'paused' && state.generation === 2) {
          off();
          resolve();
        }
      });
    });
    s.start();
    await paused;
    expect(store.get().notice).toContain(`Of ${cli.validation!.candidates.length} series leaders scored on 2 held-out starts`);
    expect(store.get().best).toEqual(cli.best);
    expect(s.snapshot()!.validation).toEqual(cli.validation);
    await s.close();
  });
});
