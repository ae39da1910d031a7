/**
 * The app's ways to show a genome beyond its own canvas: the network view (Network), the
 * embed snippet (Embed), a view window that follows the run (View, over a BroadcastChannel),
 * and, where the browser runs immersive VR, three.js's "Enter VR" button.
 */
import { addVrButton } from '../render/vr.ts';
import { newViewSource } from '../core/view-message.ts';
import { broadcastBest } from './broadcast.ts';
import { NetworkView, replayFrame } from './network-view.ts';
import type { Replay } from './replay.ts';
import type { ShareBox } from './share-box.ts';
import type { AppState } from './state.ts';
import type { Store } from './store.ts';
import type { Viewer } from './viewer.ts';
import { byId } from './dom.ts';


const hasBest = (s: AppState): boolean => Boolean(s.best && s.bestSettings && Number.isFinite(s.best.fitness));

export function installViews(store: Store<AppState>, replay: Replay, viewer: Viewer, shareBox: ShareBox): void {
  const panel = byId('network-panel', HTMLElement);
  const toggle = byId('network-toggle', HTMLButtonElement);
  const network = new NetworkView();
  panel.append(network.element);
  // Its own frame loop, running only while the panel shows; the replay advances in the viewer's.
  let frameRequest = 0;
  const tick = (nowMs: number): void => {
    frameRequest = requestAnimationFrame(tick);
    network.update(replayFrame(replay), nowMs);
  };
  toggle.addEventListener('click', () => {
    panel.hidden = !panel.hidden;
    toggle.setAttribute('aria-pressed', String(!panel.hidden));
    cancelAnimationFrame(frameRequest);
    if (!panel.hidden) frameRequest = requestAnimationFrame(tick);
  });

  const embed = byId('embed', HTMLButtonElement);
  embed.addEventListener('click', async () => {
    const copied = await shareBox.offer('embed');
    if (copied !== undefined) store.set({ notice: copied ? 'Embed code copied: paste it into any page to show this genome.' : 'Copy the embed code below into any page.' });
  });
  store.subscribe((s) => (embed.disabled = !hasBest(s)));
  embed.disabled = !hasBest(store.get());

  // The view window follows the page whose View opened it (`?app=`), though several pages run.
  const source = newViewSource();
  byId('view-window', HTMLButtonElement).addEventListener('click', () => {
    const url = new URL('view.html', document.baseURI);
    url.searchParams.set('app', source);
    window.open(url.href, 'evogait-view');
  });
  broadcastBest(store, source);
  void addVrButton(viewer.renderer, document.body);
}
