/**
 * `<evogait-player>`: replays a genome in any page, with the app's own episode code
 * (src/sim/episode.ts through src/ui/replay.ts) and scene (src/render/ through src/ui/viewer.ts).
 *
 *   <script type="module" src="…/evogait-player.js"></script>
 *   <evogait-player genome="genome=AQZ…" autoplay controls="full"></evogait-player>
 *
 * Attributes (src/widget/attributes.ts): `genome` (a share link or its `#genome=…` fragment),
 * `character`, `autoplay`, `controls` (none | minimal | full: full adds the network view),
 * `camera` (follow | fixed). Methods: `play()`, `pause()`, `reset()`; `playing`, `currentTime`
 * and `lastEpisode` (the terms of the latest episode played to its end). Events: `ready` once the
 * first frame is drawn, `error` (a CustomEvent whose `detail.message` says why) when the
 * attributes or the loading fail; the message is shown inside the element, as text.
 *
 * Built for pages we do not control: everything lives in a shadow root, styled by a
 * constructed stylesheet (no <style> or style attribute that a Content-Security-Policy would
 * refuse); text from attributes is only ever written as `textContent`. `data-state` on the
 * element says `loading`, `ready`, `error`, or `idle` (out of the document, so nothing loaded).
 *
 * A page may hold more players than a browser grants WebGL contexts (Chromium: 16). So a player
 * has its scene, and so a context, only while some of it is on screen; out of sight its episode
 * waits. One whose context the browser takes anyway (too many in view at once) says so.
 */
import type { EpisodeResult } from '../sim/episode.ts';
import { Viewer } from '../ui/viewer.ts';
import { NetworkView, replayFrame } from '../ui/network-view.ts';
import { PLAYER_ATTRIBUTES, readPlayerAttributes, type CameraMode, type ControlsMode } from './attributes.ts';
import { PlayerReplay } from './player-replay.ts';
import { sharedCharacterSource, sharedMujoco } from './shared.ts';
import { playerStyles } from './style.ts';
import { messageOf } from '../ui/dom.ts';
import { modelNotice } from '../ui/share.ts';

export type PlayerState = 'loading' | 'ready' | 'error' | 'idle';


export class EvogaitPlayer extends HTMLElement {
  static readonly observedAttributes = PLAYER_ATTRIBUTES;

  private readonly root: ShadowRoot;
  private readonly stage: HTMLElement;
  private readonly message: HTMLElement;
  private readonly bar: HTMLElement;
  private readonly playButton: HTMLButtonElement;
  private readonly resetButton: HTMLButtonElement;
  private readonly clock: HTMLElement;
  private readonly networkBox: HTMLElement;
  private canvas: HTMLCanvasElement | undefined;
  private replay: PlayerReplay | undefined;
  private viewer: Viewer | undefined;
  private network: NetworkView | undefined;
  /** Bumped by every (re)load: work of an older load is dropped when it resolves. */
  private loads = 0;
  private reloadQueued = false;
  private lastError = '';
  /** Shown once the scene is ready: a link made on another version of the model says so. */
  private note = '';
  private shownPlaying: boolean | undefined;
  private lastClockMs = -Infinity;
  /** `play()` or `pause()` called before the genome is ready: applied once it is, over `autoplay`. */
  private requestedPlay: boolean | undefined;
  private readonly visibility = new IntersectionObserver((entries) => {
    for (const e of entries) this.onScreen = e.isIntersecting;
    this.showView();
  });
  private onScreen = true;
  /** What the current load shows, once its replay is ready for a scene. */
  /** `label` names the scene, `who` the player in its buttons ("Pause the monoped"). */
  private shown: { load: number; label: string; who: string; camera: CameraMode } | undefined;

  constructor() {
    super();
    this.root = this.attachShadow({ mode: 'open' });
    this.root.adoptedStyleSheets = [playerStyles()];
    const doc = this.ownerDocument;
    const el = <K extends keyof HTMLElementTagNameMap>(tag: K, className: string, part = className): HTMLElementTagNameMap[K] => {
      const e = doc.createElement(tag);
      e.className = className;
      e.setAttribute('part', part);
      return e;
    };
    const frame = el('div', 'frame');
    this.stage = el('div', 'stage');
    this.message = el('p', 'message');
    this.message.setAttribute('role', 'status');
    this.stage.append(this.message);
    this.networkBox = el('div', 'network');
    this.networkBox.hidden = true;
    this.bar = el('div', 'bar', 'controls');
    this.bar.hidden = true;
    this.playButton = el('button', 'play');
    this.playButton.type = 'button';
    this.playButton.textContent = 'Play';
    this.playButton.addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    this.resetButton = el('button', 'reset');
    this.resetButton.type = 'button';
    this.resetButton.textContent = 'Reset';
    this.resetButton.addEventListener('click', () => this.reset());
    this.clock = el('span', 'clock');
    this.bar.append(this.playButton, this.resetButton, this.clock);
    frame.append(this.stage, this.networkBox, this.bar);
    this.root.append(frame);
  }

  connectedCallback(): void {
    // Not in the constructor: an element made by createElement may not have attributes yet.
    if (!this.dataset.state || this.state === 'idle') this.setState('loading');
    this.visibility.observe(this);
    this.queueLoad();
  }

  disconnectedCallback(): void {
    this.loads++;
    this.visibility.disconnect();
    this.teardown();
    this.setState('idle');
  }

  attributeChangedCallback(name: string, before: string | null, after: string | null): void {
    if (before === after || !this.isConnected) return;
    if (name === 'autoplay' && this.replay && this.state === 'ready') {
      if (after === null) this.pause();
      else this.play();
      return;
    }
    if ((name === 'camera' || name === 'controls') && this.state === 'ready' && !this.reloadQueued && this.restyle()) return;
    this.queueLoad();
  }

  /** Plays (or resumes) the genome's episode; called before the player is ready, it plays once it is. */
  play(): void {
    this.setPlaying(true);
  }

  /** Holds the current pose; `play()` goes on from it. Called before the player is ready, it does not autoplay. */
  pause(): void {
    this.setPlaying(false);
  }

  private setPlaying(playing: boolean): void {
    if (this.state === 'loading' || this.state === 'idle') {
      this.requestedPlay = playing; // for the replay to come
      if (this.replay) this.replay.paused = !playing; // or the one being set up
      return;
    }
    if (!this.replay || (playing && (!this.replay.item || this.state !== 'ready'))) return;
    this.replay.paused = !playing;
    this.renderControls();
  }

  /** Back to the episode's start; it plays on if it was playing. */
  reset(): void {
    this.replay?.restart();
  }

  get playing(): boolean {
    return Boolean(this.replay?.item && !this.replay.paused);
  }

  /** Simulated seconds into the current episode. */
  get currentTime(): number {
    return this.replay?.time ?? 0;
  }

  /** The fitness and terms of the latest episode played to its end (equal to the genome's evaluation), if any. */
  get lastEpisode(): EpisodeResult | undefined {
    return this.replay?.finished?.result;
  }

  get state(): PlayerState {
    // None set yet: made but never put in a document (a constructor may not set attributes).
    return (this.dataset.state as PlayerState | undefined) ?? 'idle';
  }

  /** The latest error's message, '' when there was none since the last load. */
  get error(): string {
    return this.lastError;
  }

  /** Several attributes set one after another (as a script does) cause one reload. */
  private queueLoad(): void {
    if (this.reloadQueued) return;
    this.reloadQueued = true;
    queueMicrotask(() => {
      this.reloadQueued = false;
      if (this.isConnected) void this.load();
    });
  }

  private async load(): Promise<void> {
    const load = ++this.loads;
    this.teardown();
    this.lastError = '';
    this.setState('loading');
    const config = readPlayerAttributes((name) => this.getAttribute(name));
    if (!config.ok) {
      this.fail(config.error);
      return;
    }
    this.setUpControls(config.value.controls);
    this.showMessage('Loading MuJoCo…');
    try {
      const mj = await sharedMujoco();
      if (load !== this.loads) return;
      const replay = new PlayerReplay(mj, sharedCharacterSource());
      this.replay = replay;
      this.showMessage(`Loading the ${config.value.character}…`);
      if (!(await replay.showCharacter(config.value.character)) || load !== this.loads) return;
      const shared = config.value.shared;
      // `autoplay` yields to a system that asks for reduced motion; play() and the Play button do not.
      const autoplay = config.value.autoplay && !matchMedia('(prefers-reduced-motion: reduce)').matches;
      replay.paused = !(this.requestedPlay ?? autoplay);
      this.requestedPlay = undefined;
      if (shared) replay.play({ genome: shared.genome, settings: shared.settings, expected: NaN });
      this.note = shared ? modelNotice(shared.settings.character, shared.model) : '';
      const { character, camera } = config.value;
      // The page's own name for the player, where it gives one: two monopeds on a page are told apart.
      const named = this.getAttribute('aria-label')?.trim();
      const label = named || (shared ? `the ${character}'s evolved gait` : `the ${character}, standing`);
      this.shown = { load, camera, label, who: named || `the ${character}` };
      this.showView();
    } catch (err) {
      if (load === this.loads) this.fail(messageOf(err));
    }
  }

  /** Gives the player its scene as it comes into view, and takes it away as it leaves. */
  private showView(): void {
    const shown = this.shown;
    if (!shown || shown.load !== this.loads || !this.replay) return;
    if (this.onScreen && !this.viewer) {
      try {
        this.attachView(shown);
      } catch (err) {
        this.fail(messageOf(err)); // no WebGL, say: this may run as the player scrolls into view, outside any load
        return;
      }
    } else if (!this.onScreen && this.viewer) this.detachView();
    // Out of view, there is no first frame to wait for.
    if (!this.onScreen && this.state === 'loading') this.becomeReady();
  }

  private attachView(shown: NonNullable<typeof this.shown>): void {
    const canvas = this.ownerDocument.createElement('canvas');
    canvas.className = 'scene';
    canvas.setAttribute('part', 'scene');
    canvas.setAttribute('role', 'img');
    canvas.setAttribute('aria-label', shown.label);
    // The viewer's camera takes keys (shift and the arrows orbit, the arrows pan), as the app's view does: the scene must take the focus for them.
    canvas.tabIndex = 0;
    canvas.setAttribute('aria-description', 'shift and the arrow keys orbit, the arrow keys pan, drag to orbit, wheel to zoom');
    // Taken when a page has more contexts than the browser allows (Chromium takes the oldest).
    canvas.addEventListener('webglcontextlost', () => {
      if (this.canvas === canvas) this.fail(`The browser took this player's WebGL context: the page shows more 3-D views at once than it allows (about 16 in Chromium). Show fewer players side by side, or reload the page.`);
    });
    this.stage.prepend(canvas);
    this.canvas = canvas;
    this.replay!.wake(performance.now());
    this.viewer = new Viewer(canvas, this.replay!, () => this.onFrame(shown.load));
    this.viewer.options.followCamera = shown.camera === 'follow';
  }

  /** Frees the scene and its WebGL context at once (not when garbage is collected), so that another player may have one. */
  private detachView(): void {
    const { viewer, canvas } = this;
    this.viewer = this.canvas = undefined;
    this.replay?.rest(performance.now());
    viewer?.dispose();
    if (viewer && !viewer.renderer.getContext().isContextLost()) viewer.renderer.forceContextLoss();
    canvas?.remove();
  }

  private becomeReady(): void {
    this.requestedPlay = undefined;
    this.showMessage(this.note);
    // A strip along the scene's foot, not over it: the replay stays visible and draggable.
    this.message.classList.toggle('note', this.note !== '');
    this.setState('ready');
    this.renderControls();
    this.dispatchEvent(new Event('ready'));
  }

  private onFrame(load: number): void {
    if (load !== this.loads || !this.replay) return;
    const now = performance.now();
    if (this.state !== 'ready') this.becomeReady();
    this.network?.update(replayFrame(this.replay), now);
    if (this.playing !== this.shownPlaying) this.renderControls();
    if (now - this.lastClockMs > 100) {
      this.lastClockMs = now;
      this.clock.textContent = this.replay.item ? `${this.currentTime.toFixed(1)} s` : '';
    }
  }

  /** Applies a changed `camera` or `controls` to the running player; false when the attributes need a reload (or fail). */
  private restyle(): boolean {
    const config = readPlayerAttributes((name) => this.getAttribute(name));
    if (!config.ok || !this.shown) return false;
    this.shown.camera = config.value.camera;
    if (this.viewer) this.viewer.options.followCamera = config.value.camera === 'follow';
    this.setUpControls(config.value.controls);
    return true;
  }


  private setUpControls(mode: ControlsMode): void {
    this.bar.hidden = mode === 'none';
    this.networkBox.hidden = mode !== 'full';
    if (mode === 'full' && !this.network) {
      this.network = new NetworkView(this.ownerDocument);
      this.networkBox.replaceChildren(this.network.element);
    } else if (mode !== 'full' && this.network) {
      this.network = undefined;
      this.networkBox.replaceChildren();
    }
    this.renderControls();
  }

  private renderControls(): void {
    const hasGenome = Boolean(this.replay?.item);
    this.shownPlaying = this.playing;
    this.playButton.textContent = this.shownPlaying ? 'Pause' : 'Play';
    const who = this.shown ? ` ${this.shown.who}` : '';
    this.playButton.setAttribute('aria-label', `${this.playButton.textContent}${who}`);
    this.resetButton.setAttribute('aria-label', `Reset${who}`);
    this.playButton.disabled = !hasGenome || this.state !== 'ready';
    this.resetButton.disabled = !hasGenome || this.state !== 'ready';
  }

  private fail(message: string): void {
    this.teardown();
    this.bar.hidden = this.networkBox.hidden = true;
    this.lastError = message;
    this.setState('error');
    this.message.setAttribute('role', 'alert');
    this.message.classList.remove('note');
    this.message.classList.add('error');
    this.message.textContent = message;
    this.message.hidden = false;
    this.dispatchEvent(new CustomEvent('error', { detail: { message } }));
  }

  private showMessage(text: string): void {
    this.message.setAttribute('role', 'status');
    this.message.classList.remove('error', 'note');
    this.message.textContent = text;
    this.message.hidden = text === '';
  }

  private setState(state: PlayerState): void {
    this.dataset.state = state;
  }

  /** Frees the scene, the renderer and the Sims of the current load. */
  private teardown(): void {
    this.detachView();
    this.replay?.dispose();
    this.replay = this.network = this.shown = undefined;
    this.networkBox.replaceChildren();
    this.shownPlaying = undefined;
  }
}
