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
 * element says `loading`, `ready` or `error`.
 */
import type { EpisodeResult } from '../sim/episode.ts';
import { Viewer } from '../ui/viewer.ts';
import { NetworkView, replayFrame } from '../ui/network-view.ts';
import { PLAYER_ATTRIBUTES, readPlayerAttributes, type ControlsMode } from './attributes.ts';
import { PlayerReplay } from './player-replay.ts';
import { sharedCharacterSource, sharedMujoco } from './shared.ts';
import { playerStyles } from './style.ts';
import { messageOf } from '../ui/dom.ts';
import { modelNotice } from '../ui/share.ts';

export type PlayerState = 'loading' | 'ready' | 'error';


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
    if (!this.dataset.state) this.setState('loading');
    this.queueLoad();
  }

  disconnectedCallback(): void {
    this.loads++;
    this.teardown();
  }

  attributeChangedCallback(name: string, before: string | null, after: string | null): void {
    if (before === after || !this.isConnected) return;
    if (name === 'autoplay' && this.replay && this.state === 'ready') {
      if (after === null) this.pause();
      else this.play();
      return;
    }
    this.queueLoad();
  }

  /** Plays (or resumes) the genome's episode. */
  play(): void {
    if (!this.replay?.item) return;
    this.replay.paused = false;
    this.renderControls();
  }

  /** Holds the current pose; `play()` goes on from it. */
  pause(): void {
    if (!this.replay) return;
    this.replay.paused = true;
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
    return (this.dataset.state as PlayerState | undefined) ?? 'loading';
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
      replay.paused = !config.value.autoplay;
      if (shared) replay.play({ genome: shared.genome, settings: shared.settings, expected: NaN });
      this.note = shared ? modelNotice(shared.settings.character, shared.model) : '';
      const canvas = this.ownerDocument.createElement('canvas');
      canvas.className = 'scene';
      canvas.setAttribute('part', 'scene');
      canvas.setAttribute('aria-label', `${config.value.character} replay`);
      this.stage.prepend(canvas);
      this.canvas = canvas;
      this.viewer = new Viewer(canvas, replay, () => this.onFrame(load));
      this.viewer.options.followCamera = config.value.camera === 'follow';
    } catch (err) {
      if (load === this.loads) this.fail(messageOf(err));
    }
  }

  private onFrame(load: number): void {
    if (load !== this.loads || !this.replay) return;
    const now = performance.now();
    if (this.state !== 'ready') {
      this.showMessage(this.note);
      // A strip along the scene's foot, not over it: the replay stays visible and draggable.
      this.message.classList.toggle('note', this.note !== '');
      this.setState('ready');
      this.renderControls();
      this.dispatchEvent(new Event('ready'));
    }
    this.network?.update(replayFrame(this.replay), now);
    if (this.playing !== this.shownPlaying) this.renderControls();
    if (now - this.lastClockMs > 100) {
      this.lastClockMs = now;
      this.clock.textContent = this.replay.item ? `${this.currentTime.toFixed(1)} s` : '';
    }
  }

  private setUpControls(mode: ControlsMode): void {
    this.bar.hidden = mode === 'none';
    this.networkBox.hidden = mode !== 'full';
    if (mode === 'full') {
      this.network = new NetworkView(this.ownerDocument);
      this.networkBox.replaceChildren(this.network.element);
    }
    this.renderControls();
  }

  private renderControls(): void {
    const hasGenome = Boolean(this.replay?.item);
    this.shownPlaying = this.playing;
    this.playButton.textContent = this.shownPlaying ? 'Pause' : 'Play';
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
    this.viewer?.dispose();
    this.replay?.dispose();
    this.canvas?.remove();
    this.viewer = this.replay = this.canvas = this.network = undefined;
    this.networkBox.replaceChildren();
    this.shownPlaying = undefined;
  }
}
