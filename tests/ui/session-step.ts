/** For the session's tests: one generation stepped, awaited as the page would see it. */
import type { EvolutionSession } from '../../src/ui/session.ts';
import type { AppState } from '../../src/ui/state.ts';
import type { Store } from '../../src/ui/store.ts';

/** Steps one generation and waits until the session has paused after it. */
export async function step(s: EvolutionSession, store: Store<AppState>, generation: number): Promise<void> {
  const done = new Promise<void>((resolve, reject) => {
    const off = store.subscribe((state) => {
      if (state.error) reject(new Error(state.error));
      if (state.phase === 'paused' && state.generation === generation) {
        off();
        resolve();
      }
    });
  });
  s.step();
  await done;
}
