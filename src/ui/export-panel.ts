/**
 * The HUD's "Export" menu and the replay's push controls: the replayed episode as a glTF or
 * BVH download (src/export/), a WebM video of the view (video.ts), "Replay from start", and
 * ctrl+drag to push the character (push.ts) with the HUD marked while the episode is perturbed.
 *
 * Built here rather than in index.html. For tests: `#view[data-perturbed]` while the episode
 * shown was pushed, `#view[data-pushing]` (the body's name) while a body is held, and
 * `#export-status[data-state]` ('recording', 'done' or 'failed'); `#export-nothing` shows while nothing is replayed.
 */
import { score } from '../core/fitness.ts';
import { quote } from '../core/quote.ts';
import { numberFromText, type Result } from '../core/settings.ts';
import { MOTION_FORMATS, writeMotion, type MotionFormat } from '../export/format.ts';
import { formatBytes } from './bytes.ts';
import { PushControl } from './push.ts';
import type { Replay } from './replay.ts';
import { MAX_VIDEO_SECONDS, VIDEO_SIZES, recordVideo, videoProblem } from './video.ts';
import type { Viewer } from './viewer.ts';
import './export-panel.css';

const DEFAULT_VIDEO_SECONDS = 5;

export class ExportPanel {
  private readonly status: HTMLElement;
  private readonly nothingShown: HTMLElement;
  private readonly perturbedLine: HTMLElement;
  private readonly restart: HTMLButtonElement;
  private readonly pause: HTMLButtonElement;
  private readonly motionButtons: HTMLButtonElement[] = [];
  private readonly videoButton: HTMLButtonElement;
  private readonly seconds: HTMLInputElement;
  private readonly size: HTMLSelectElement;
  private readonly hud: HTMLInputElement;
  private readonly push: PushControl;
  private recording = false;

  constructor(
    private readonly replay: Replay,
    private readonly viewer: Viewer,
    private readonly canvas: HTMLCanvasElement,
    hudPanel: HTMLElement,
    private readonly report: (r: Result<string>) => void,
  ) {
    const buttons = hudPanel.querySelector('.buttons');
    const check = hudPanel.querySelector('#check');
    if (!buttons || !check) throw new Error('the HUD lacks its buttons or its check line');

    this.restart = button('Replay from start', 'replay-restart');
    this.restart.title = 'Plays the episode again from its start, exactly as evaluated (undoes pushes)';
    this.restart.addEventListener('click', () => this.restartReplay());
    // Motion that starts by itself must be possible to stop (WCAG 2.2.2); an animator also holds a pose to look at it.
    this.pause = button('Pause replay', 'replay-pause');
    this.pause.addEventListener('click', () => {
      this.replay.paused = !this.replay.paused;
      this.update();
    });
    buttons.append(this.pause, this.restart);

    this.perturbedLine = element('p', { id: 'perturbed', hidden: true });
    this.perturbedLine.textContent = 'Perturbed by a push: this episode is no longer the genome’s evaluation. “Replay from start” replays it exactly.';
    check.after(this.perturbedLine);

    const menu = element('details', { id: 'export' });
    const summary = element('summary');
    summary.textContent = 'Export';
    const motion = element('div', { className: 'row' });
    motion.append(label('Motion'));
    for (const format of Object.keys(MOTION_FORMATS) as MotionFormat[]) {
      const b = button(`${format === 'glb' ? 'glTF' : 'BVH'} (.${format})`, `export-${format}`);
      b.title = `The replayed episode as ${MOTION_FORMATS[format].label}, for Blender and other animation software`;
      b.addEventListener('click', () => void this.exportMotion(format));
      this.motionButtons.push(b);
      motion.append(b);
    }
    const video = element('div', { className: 'row' });
    this.seconds = element('input', { id: 'video-seconds', type: 'number', min: '1', max: '120', step: '1', value: String(DEFAULT_VIDEO_SECONDS) });
    this.seconds.setAttribute('aria-label', 'video length (s)');
    this.size = element('select', { id: 'video-size' });
    this.size.setAttribute('aria-label', 'video size');
    for (const s of VIDEO_SIZES) this.size.append(new Option(`${s.width} × ${s.height}`, `${s.width}x${s.height}`));
    this.hud = element('input', { id: 'video-hud', type: 'checkbox', checked: true });
    const hudLabel = element('label');
    hudLabel.append(this.hud, ' HUD');
    const secondsLabel = element('label');
    secondsLabel.append(this.seconds, ' s');
    this.videoButton = button('Record WebM', 'export-video');
    this.videoButton.addEventListener('click', () => void this.recordVideo());
    video.append(label('Video'), secondsLabel, this.size, hudLabel, this.videoButton);
    // Before anything is replayed the view holds a still figure: no motion or video to give.
    this.nothingShown = element('p', { id: 'export-nothing' });
    this.nothingShown.textContent = 'Nothing is replayed yet: evolve, open a genome link or pick one of the evolved gaits, then export its motion or a video.';
    this.status = element('p', { id: 'export-status' });
    this.status.setAttribute('aria-live', 'polite');
    menu.append(summary, this.nothingShown, motion, video, this.status);
    this.perturbedLine.after(menu);

    this.push = new PushControl(canvas, () => this.viewer.shown, (spring) => {
      if (spring) canvas.dataset.pushing = this.viewer.shown?.sim.nameOf('body', spring.body) || String(spring.body);
      else delete canvas.dataset.pushing;
    });
    // The spring pulls before every step of the replay's own Sim; a spring on another Sim (the character changed) lets go.
    replay.disturb = (sim) => {
      const spring = this.push.spring;
      if (!spring) return false;
      if (this.viewer.shown?.sim !== sim) {
        this.push.release();
        return false;
      }
      spring.apply(sim);
      return true;
    };
    viewer.afterRender.add(() => this.update());
  }

  /** Refreshes what depends on the replay: the perturbed mark and which buttons work. */
  private update(): void {
    const perturbed = this.replay.perturbed && Boolean(this.replay.episode);
    if (this.perturbedLine.hidden === perturbed) this.perturbedLine.hidden = !perturbed;
    if ((this.canvas.dataset.perturbed === 'true') !== perturbed) this.canvas.dataset.perturbed = String(perturbed);
    const playing = Boolean(this.replay.item);
    this.restart.disabled = !playing;
    this.pause.disabled = !playing;
    const label = this.replay.paused ? 'Play replay' : 'Pause replay';
    if (this.pause.textContent !== label) this.pause.textContent = label;
    if (this.nothingShown.hidden !== playing) this.nothingShown.hidden = playing;
    for (const b of this.motionButtons) b.disabled = !playing || this.recording;
    this.videoButton.disabled = !playing || this.recording;
  }

  private restartReplay(): void {
    this.push.release();
    this.replay.replayFromStart();
  }

  private async exportMotion(format: MotionFormat): Promise<void> {
    try {
      this.push.release();
      const recorded = this.replay.record();
      if (!recorded) return;
      this.report({ ok: true, value: '' });
      const bytes = await writeMotion(format, recorded.model, recorded.frames);
      const { settings } = this.replay.item!;
      const name = `evogait-${settings.character}-${settings.fitness.command}.${format}`;
      download(new Blob([bytes as Uint8Array<ArrayBuffer>], { type: MOTION_FORMATS[format].mime }), name);
      const fps = Number((1 / recorded.frames.frameTime).toFixed(3));
      this.setStatus('done', `Saved ${name}: ${recorded.frames.qpos.length} frames at ${fps} fps, ${formatBytes(bytes.length)}.`);
    } catch (err) {
      this.setStatus('failed', '');
      this.report({ ok: false, error: `The motion could not be exported: ${err instanceof Error ? err.message : String(err)}` });
    }
  }

  private async recordVideo(): Promise<void> {
    const [width, height] = this.size.value.split('x').map(Number);
    // A number box holds '' for no number (emptied, or text it could not read).
    const text = this.seconds.value;
    const options = { seconds: numberFromText(text), width, height, hud: this.hud.checked ? () => this.hudLines() : undefined };
    const problem = Number.isFinite(options.seconds) ? videoProblem(options) : `the video length must be a number of seconds, more than 0 and at most ${MAX_VIDEO_SECONDS}; the box holds ${quote(text)}`;
    if (problem) {
      this.report({ ok: false, error: `No video recorded: ${problem}.` });
      return;
    }
    this.report({ ok: true, value: '' }); // an earlier refusal no longer stands
    this.recording = true;
    this.setStatus('recording', `Recording ${options.seconds} s at ${width} × ${height}…`);
    try {
      this.replay.paused = false; // a video of a held pose would be a picture
      this.replay.replayFromStart();
      const blob = await recordVideo(this.viewer, this.canvas, options);
      const name = `evogait-${this.replay.spec?.id ?? 'view'}-${width}x${height}.webm`;
      download(blob, name);
      this.setStatus('done', `Saved ${name}: ${options.seconds} s, ${formatBytes(blob.size)}.`);
    } catch (err) {
      this.setStatus('failed', '');
      this.report({ ok: false, error: `No video recorded: ${err instanceof Error ? err.message : String(err)}` });
    } finally {
      this.recording = false;
    }
  }

  /** What the video's HUD shows: the character and command, the episode's time and live fitness. */
  private hudLines(): string[] {
    const { spec, item, episode } = this.replay;
    if (!spec || !item || !episode) return [`evogait · ${spec?.label ?? ''}`];
    const terms = episode.done ? episode.result().terms : episode.liveTerms();
    const fitness = score(terms, item.settings.fitness);
    return [
      `evogait · ${spec.label} · ${item.settings.fitness.command}`,
      `t = ${episode.time.toFixed(2)} s · Z = ${fitness.toFixed(3)} · ${terms.distance.toFixed(2)} m${this.replay.perturbed ? ' · perturbed' : ''}`,
    ];
  }

  private setStatus(state: string, text: string): void {
    this.status.dataset.state = state;
    this.status.textContent = text;
  }
}

function download(blob: Blob, name: string): void {
  const url = URL.createObjectURL(blob);
  const a = element('a', { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  // Give the download time to read the data before the URL goes.
  setTimeout(() => URL.revokeObjectURL(url), 30_000);
}

function element<K extends keyof HTMLElementTagNameMap>(tag: K, props: Partial<HTMLElementTagNameMap[K]> = {}): HTMLElementTagNameMap[K] {
  return Object.assign(document.createElement(tag), props);
}

function button(text: string, id: string): HTMLButtonElement {
  const b = element('button', { id, type: 'button' });
  b.textContent = text;
  return b;
}

function label(text: string): HTMLElement {
  const span = element('span', { className: 'label' });
  span.textContent = text;
  return span;
}
