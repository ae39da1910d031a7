/**
 * A notice outlives short generations: a generation with nothing to say leaves a notice up for
 * NOTICE_HOLD_MS, so that a run of small, fast generations does not wipe it before it is read;
 * after that, such a generation clears it.
 */
import { describe, expect, it } from 'vitest';
import { nodeCharacterSource } from '../../src/characters/model-xml-node.ts';
import { DEFAULT_SETTINGS, cloneSettings } from '../../src/core/settings.ts';
import { InlineEvaluator } from '../../src/evaluate/inline.ts';
import { EvolutionSession, NOTICE_HOLD_MS } from '../../src/ui/session.ts';
import { initialState, type AppState } from '../../src/ui/state.ts';
import { createStore } from '../../src/ui/store.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { step } from './session-step.ts';

describe('notices during a run', () => {
  it('stay up for NOTICE_HOLD_MS across generations with nothing to say, then go', async () => {
    const mj = await loadMujoco();
    const settings = cloneSettings(DEFAULT_SETTINGS);
    settings.evolution.populationSize = 4;
    settings.episode.seconds = 0.5;
    const store = createStore<AppState>({ ...initialState(settings, 1), phase: 'idle' });
    let clock = 0;
    const session = new EvolutionSession({ store, createEvaluator: () => new InlineEvaluator(mj, nodeCharacterSource), now: () => clock });
    await step(session, store, 0);

    // As the panel shows a change's note.
    const note = session.setSetting('eta', 0.02);
    if (!note.ok) throw new Error(note.error);
    store.set({ notice: note.value });
    expect(store.get().notice).toContain('takes effect from the next generation');
    await step(session, store, 1);
    const reevaluated = store.get().notice;
    expect(reevaluated).toContain('Re-evaluated the population under the new η (energy weight)');

    clock += NOTICE_HOLD_MS - 1;
    await step(session, store, 2);
    expect(store.get().notice).toBe(reevaluated);

    clock += 1;
    await step(session, store, 3);
    expect(store.get().notice).toBe('');
    await session.close();
  });
});
