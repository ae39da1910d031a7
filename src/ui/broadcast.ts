/**
 * The app's side of the view windows: after every generation and every change of the best (a
 * re-scoring, an opened link) it posts the best to the BroadcastChannel that its view windows
 * (view.html) listen on, and answers a view that opens with the current best. A reset, and the
 * page going away (closed or reloaded), end what the views show, so that none goes on showing
 * a run that is gone as if it were running. Every message is signed with the page's `source`,
 * so that a view follows one page where several run (see view-page.ts).
 */
import { modelFingerprintOf } from '../characters/registry.ts';
import { encodeGenomeFragment } from '../core/genome-url.ts';
import { VIEW_CHANNEL, parseViewMessage, type BestMessage, type EndMessage } from '../core/view-message.ts';
import type { AppState } from './state.ts';
import type { Store } from './store.ts';

/** The message for the page's best, or undefined while there is none to show. */
export function bestMessage(s: AppState): BestMessage | undefined {
  if (!s.best || !s.bestSettings || !Number.isFinite(s.best.fitness)) return undefined;
  const last = s.history[s.history.length - 1];
  return {
    kind: 'best',
    generation: s.bestSource === 'run' ? s.generation : -1,
    fitness: s.best.fitness,
    genome: encodeGenomeFragment(s.bestSettings, s.best.genome, modelFingerprintOf(s.bestSettings.character)),
    ...(s.bestSource === 'run' && last ? { summary: { ...last } } : {}),
    ...(s.bestSource === 'link' ? { from: s.sharedFrom } : {}),
  };
}

/** Posts the best to the view windows from now on, signed `source`; returns a function that stops it. */
export function broadcastBest(store: Store<AppState>, source: string): () => void {
  if (typeof BroadcastChannel === 'undefined') return () => {};
  const channel = new BroadcastChannel(VIEW_CHANNEL);
  const post = (s: AppState): void => {
    const m = bestMessage(s);
    if (m) channel.postMessage({ ...m, source });
  };
  channel.onmessage = (e: MessageEvent) => {
    const m = parseViewMessage(e.data);
    // A view that names a page asks that page only.
    if (m.ok && m.value.kind === 'hello' && (m.value.source === undefined || m.value.source === source)) post(store.get());
  };
  const end = (why: string, gone = false): void => channel.postMessage({ kind: 'end', reasons: [why], source, ...(gone ? { gone } : {}) } satisfies EndMessage);
  const unsubscribe = store.subscribe((s, prev) => {
    if (prev.generation >= 0 && s.generation < 0 && !bestMessage(s)) end('the run was reset in the app');
    // Every generation, so the views count them too, even when the best stays the same.
    // And when a genome shown outside a run is named, which comes after the genome itself.
    else if (s.best !== prev.best || s.bestSettings !== prev.bestSettings || s.generation !== prev.generation || (s.bestSource === 'link' && s.sharedFrom !== prev.sharedFrom)) post(s);
  });
  const gone = (): void => end('the app page was closed or reloaded', true);
  window.addEventListener('pagehide', gone);
  return () => {
    unsubscribe();
    window.removeEventListener('pagehide', gone);
    channel.close();
  };
}
