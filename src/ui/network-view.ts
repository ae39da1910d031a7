/**
 * The controller made visible, for the app, the view window and the widget: inputs → CPG
 * neurons → outputs on a 2D canvas (node colour = activation, edge width = |weight|, warm for
 * positive, blue for negative), live traces of every CPG neuron and output over the last
 * seconds, and the replay's live fitness terms d, e, p and steps as text.
 *
 * Everything is built with DOM APIs and drawn on the canvas; styles are set through CSSOM
 * (`element.style`), which a strict Content-Security-Policy allows. For tests the element
 * carries `data-frames` (drawings so far), `data-neurons` (current CPG outputs, JSON) and
 * `data-terms` (the live terms shown, JSON).
 */
import type { FitnessTerms } from '../core/fitness.ts';
import { GENE_LIMITS, geneLayout, type NetworkShape } from '../core/network.ts';
import type { Replay } from './replay.ts';

/** Seconds of history the traces show. */
const TRACE_SECONDS = 4;
/** Samples kept per trace: one per drawn frame at 60 Hz is plenty. */
const TRACE_CAPACITY = 256;
/** Redraws at most this often (ms): a canvas of a few hundred nodes and edges per frame would cost frame time. */
const DRAW_INTERVAL_MS = 40;

/** What the view draws in one frame. Arrays are read, never kept. */
export interface NetworkFrame {
  shape: NetworkShape;
  genome: ArrayLike<number>;
  /** Counts episodes: the traces restart with each. */
  episode: number;
  /** Simulated seconds since the episode started. */
  time: number;
  inputs: ArrayLike<number>;
  neuronOutputs: ArrayLike<number>;
  outputs: ArrayLike<number>;
  /** Per output, 1 while its leg is on the ground (with gated reflexes: which reflex row acts). */
  stance?: ArrayLike<number>;
  /** The live fitness terms; read only when the view draws. */
  terms: () => FitnessTerms;
}

/** The frame of what `replay` plays now, or undefined when nothing plays. */
export function replayFrame(replay: Replay): NetworkFrame | undefined {
  const { episode, item } = replay;
  if (!episode || !item) return undefined;
  const network = episode.network;
  return {
    shape: network.shape,
    genome: item.genome,
    episode: replay.episodeNumber,
    time: episode.time,
    inputs: episode.inputs,
    neuronOutputs: network.neuronOutputs,
    outputs: network.outputs,
    stance: network.stance,
    terms: () => (episode.done ? episode.result().terms : episode.liveTerms()),
  };
}

/** The latest `TRACE_CAPACITY` samples of a fixed set of signals, with their times. */
export class Traces {
  readonly times = new Float64Array(TRACE_CAPACITY);
  readonly values: Float64Array[];
  /** Samples written so far (the newest is at (count − 1) mod capacity). */
  count = 0;

  constructor(readonly signals: number) {
    this.values = Array.from({ length: signals }, () => new Float64Array(TRACE_CAPACITY));
  }

  clear(): void {
    this.count = 0;
  }

  push(time: number, sample: ArrayLike<number>, offset = 0): void {
    const at = this.count % TRACE_CAPACITY;
    this.times[at] = time;
    for (let s = 0; s < this.signals; s++) this.values[s][at] = sample[offset + s];
    this.count++;
  }

  /** Index of the k-th sample from the oldest kept. */
  index(k: number): number {
    const kept = Math.min(this.count, TRACE_CAPACITY);
    return (this.count - kept + k) % TRACE_CAPACITY;
  }

  get kept(): number {
    return Math.min(this.count, TRACE_CAPACITY);
  }
}

/** A colour for an activation in [−1, 1]: blue through pale grey to warm orange. */
export function activationColour(a: number): string {
  const t = Number.isFinite(a) ? Math.max(-1, Math.min(1, a)) : 0;
  const grey = [214, 220, 226];
  const end = t >= 0 ? [232, 106, 30] : [38, 110, 214];
  const k = Math.abs(t);
  const c = grey.map((g, i) => Math.round(g + (end[i] - g) * k));
  return `rgb(${c[0]} ${c[1]} ${c[2]})`;
}

const TRACE_COLOURS = ['#d9480f', '#1971c2', '#2b8a3e', '#862e9c', '#e67700', '#0b7285', '#c2255c', '#5c940d', '#364fc7', '#a61e4d', '#087f5b', '#5f3dc4', '#d9480f'];

export class NetworkView {
  readonly element: HTMLElement;
  private readonly canvas: HTMLCanvasElement;
  private readonly termsLine: HTMLElement;
  private traces: Traces | undefined;
  private tracedEpisode = -1;
  private lastDrawMs = -Infinity;
  private frames = 0;
  private readonly sample = new Float64Array(64);

  constructor(doc: Document = document) {
    this.element = doc.createElement('div');
    this.element.className = 'network-view';
    const s = this.element.style;
    s.display = 'flex';
    s.flexDirection = 'column';
    s.gap = '2px';
    s.minHeight = '0';
    this.canvas = doc.createElement('canvas');
    this.canvas.setAttribute('aria-label', 'controller network: inputs, CPG neurons, outputs, and their traces');
    this.canvas.style.flex = '1 1 auto';
    this.canvas.style.minHeight = '0';
    this.canvas.style.width = '100%';
    this.termsLine = doc.createElement('p');
    this.termsLine.className = 'live-terms';
    this.termsLine.style.margin = '0';
    this.termsLine.style.fontVariantNumeric = 'tabular-nums';
    this.termsLine.textContent = 'no episode';
    // The letters are the paper's (equations 1–5); a reader who has not read it is told here.
    this.termsLine.title = "The episode's fitness terms so far: d, the time near the moving target (s, Σ d(t)); e, the energy of the joint accelerations (Σ e(t)); p, the time in a penalty state, fallen or touching the floor (s); steps, the steps counted toward s_max; t, the simulated time.";
    this.element.append(this.canvas, this.termsLine);
  }

  /** Draws `frame` (or the empty state), at most every `DRAW_INTERVAL_MS`; `nowMs` is the page's clock. */
  update(frame: NetworkFrame | undefined, nowMs: number): void {
    if (frame) this.record(frame);
    if (nowMs - this.lastDrawMs < DRAW_INTERVAL_MS) return;
    this.lastDrawMs = nowMs;
    this.draw(frame);
  }

  private record(frame: NetworkFrame): void {
    const { neurons, outputs } = frame.shape;
    const signals = neurons + outputs;
    if (!this.traces || this.traces.signals !== signals || this.tracedEpisode !== frame.episode) {
      if (this.traces?.signals !== signals) this.traces = new Traces(signals);
      this.traces.clear();
      this.tracedEpisode = frame.episode;
    }
    const traces = this.traces;
    const newest = traces.count > 0 ? traces.times[(traces.count - 1) % TRACE_CAPACITY] : -Infinity;
    if (frame.time <= newest) return; // paused, or the same step drawn twice
    const sample = signals <= this.sample.length ? this.sample : new Float64Array(signals);
    for (let i = 0; i < neurons; i++) sample[i] = frame.neuronOutputs[i];
    for (let m = 0; m < outputs; m++) sample[neurons + m] = frame.outputs[m];
    traces.push(frame.time, sample);
  }

  private draw(frame: NetworkFrame | undefined): void {
    const canvas = this.canvas;
    const dpr = Math.min(globalThis.devicePixelRatio ?? 1, 2);
    const w = Math.max(1, Math.round(canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(canvas.clientHeight * dpr));
    if (canvas.width !== w || canvas.height !== h) {
      canvas.width = w;
      canvas.height = h;
    }
    const ctx = canvas.getContext('2d');
    if (!ctx) return;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const cw = w / dpr;
    const ch = h / dpr;
    ctx.clearRect(0, 0, cw, ch);
    this.frames++;
    this.element.dataset.frames = String(this.frames);
    if (!frame) {
      this.termsLine.textContent = 'no episode';
      delete this.element.dataset.neurons;
      delete this.element.dataset.terms;
      return;
    }
    const split = Math.round(cw * 0.58);
    drawDiagram(ctx, frame, 0, 0, split, ch);
    if (this.traces) drawTraces(ctx, this.traces, frame.shape, frame.time, split + 6, 0, cw - split - 6, ch);

    const t = frame.terms();
    const shown = { d: t.sumD, e: t.sumE, p: t.penaltyTime, steps: t.steps };
    this.termsLine.textContent = `d ${fmt(shown.d, 2)} s · e ${fmt(shown.e, 1)} · p ${fmt(shown.p, 2)} s · steps ${shown.steps} · t ${fmt(frame.time, 2)} s`;
    this.element.dataset.terms = JSON.stringify(shown);
    this.element.dataset.neurons = JSON.stringify(Array.from(frame.neuronOutputs, (v) => Number(v.toFixed(4))));
  }
}

function fmt(v: number, digits: number): string {
  return Number.isFinite(v) ? v.toFixed(digits) : '–';
}

/** Node centres of a column of `n` nodes in [y0, y0 + h]. */
function column(n: number, x: number, y0: number, h: number): [number, number][] {
  const gap = h / Math.max(n, 1);
  return Array.from({ length: n }, (_, i) => [x, y0 + gap * (i + 0.5)]);
}

/** Inputs on the left, CPG neurons in the middle (with their recurrent weights), outputs on the right. */
function drawDiagram(ctx: CanvasRenderingContext2D, f: NetworkFrame, x0: number, y0: number, w: number, h: number): void {
  const { inputs: nIn, outputs: nOut, neurons: n } = f.shape;
  const layout = geneLayout(f.shape);
  const g = f.genome;
  const pad = 8;
  const inputsAt = column(nIn, x0 + pad + 4, y0 + 2, h - 4);
  const outputsAt = column(nOut, x0 + w - pad - 4, y0 + 2, h - 4);
  const neuronsAt = column(n, x0 + w / 2, y0 + h * 0.15, h * 0.7);
  const edge = (a: [number, number], b: [number, number], weight: number, bound: number) => {
    if (!Number.isFinite(weight) || weight === 0) return;
    ctx.strokeStyle = weight > 0 ? 'rgb(232 106 30 / 0.55)' : 'rgb(38 110 214 / 0.55)';
    ctx.lineWidth = 0.3 + 3 * Math.min(1, Math.abs(weight) / bound);
    ctx.beginPath();
    ctx.moveTo(a[0], a[1]);
    ctx.lineTo(b[0], b[1]);
    ctx.stroke();
  };
  if (n === 0) {
    for (let m = 0; m < nOut; m++) for (let k = 0; k < nIn; k++) edge(inputsAt[k], outputsAt[m], g[layout.inputWeights.offset + m * nIn + k], GENE_LIMITS.inputWeight.bound);
  } else {
    for (let i = 0; i < n; i++) for (let k = 0; k < nIn; k++) edge(inputsAt[k], neuronsAt[i], g[layout.inputWeights.offset + i * nIn + k], GENE_LIMITS.inputWeight.bound);
    for (let m = 0; m < nOut; m++) for (let i = 0; i < n; i++) edge(neuronsAt[i], outputsAt[m], g[layout.outputWeights.offset + m * n + i], GENE_LIMITS.outputWeight.bound);
    // Reflexes beside the CPG: straight input → output lines, under the CPG's.
    // With the gate, the row each output uses now (its stance or its swing reflexes).
    const r = layout.reflexWeights;
    const sw = layout.swingReflexWeights;
    for (let m = 0; r.length && m < nOut; m++) {
      const row = sw.length && f.stance?.[m] === 0 ? sw : r;
      for (let k = 0; k < nIn; k++) edge(inputsAt[k], outputsAt[m], g[row.offset + m * nIn + k], GENE_LIMITS.inputWeight.bound);
    }
    // Recurrent weights W[i][j] (j → i): arcs bulging to the right of the neuron column; self-weights as loops.
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) {
        const weight = g[layout.weights.offset + i * n + j];
        if (!Number.isFinite(weight) || weight === 0) continue;
        ctx.strokeStyle = weight > 0 ? 'rgb(232 106 30 / 0.7)' : 'rgb(38 110 214 / 0.7)';
        ctx.lineWidth = 0.3 + 3 * Math.min(1, Math.abs(weight) / GENE_LIMITS.weight.bound);
        const [xj, yj] = neuronsAt[j];
        const [xi, yi] = neuronsAt[i];
        ctx.beginPath();
        if (i === j) ctx.arc(xi + 11, yi, 6, 0, 2 * Math.PI);
        else {
          ctx.moveTo(xj, yj);
          ctx.quadraticCurveTo(xj + (j < i ? 26 : -26), (yi + yj) / 2, xi, yi);
        }
        ctx.stroke();
      }
    }
  }
  const node = (at: [number, number], r: number, activation: number) => {
    ctx.fillStyle = activationColour(activation);
    ctx.strokeStyle = '#4a5561';
    ctx.lineWidth = 0.8;
    ctx.beginPath();
    ctx.arc(at[0], at[1], r, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
  };
  const inR = Math.max(1.5, Math.min(5, (h / Math.max(nIn, 1)) * 0.38));
  const outR = Math.max(1.5, Math.min(6, (h / Math.max(nOut, 1)) * 0.38));
  for (let k = 0; k < nIn; k++) node(inputsAt[k], inR, f.inputs[k]);
  // Neuron outputs σ ∈ [0, 1] are shown on the same scale as the others: 0.5 is neutral.
  for (let i = 0; i < n; i++) node(neuronsAt[i], 8, 2 * f.neuronOutputs[i] - 1);
  for (let m = 0; m < nOut; m++) node(outputsAt[m], outR, f.outputs[m]);
}

/** Two strips: the CPG neurons' σ in [0, 1] above, the outputs in [−1, 1] below, over the last seconds. */
function drawTraces(ctx: CanvasRenderingContext2D, traces: Traces, shape: NetworkShape, now: number, x0: number, y0: number, w: number, h: number): void {
  const { neurons, outputs } = shape;
  const strips: { from: number; count: number; lo: number; hi: number; label: string }[] = [];
  if (neurons > 0) strips.push({ from: 0, count: neurons, lo: 0, hi: 1, label: 'CPG σ' });
  strips.push({ from: neurons, count: outputs, lo: -1, hi: 1, label: 'outputs' });
  const stripH = h / strips.length;
  const t0 = now - TRACE_SECONDS;
  ctx.font = '9px system-ui, sans-serif';
  strips.forEach((strip, s) => {
    const top = y0 + s * stripH + 2;
    const sh = stripH - 4;
    ctx.fillStyle = 'rgb(240 243 246)';
    ctx.fillRect(x0, top, w, sh);
    ctx.fillStyle = '#6a737d';
    ctx.fillText(strip.label, x0 + 3, top + 10);
    const y = (v: number) => top + sh - ((Math.max(strip.lo, Math.min(strip.hi, v)) - strip.lo) / (strip.hi - strip.lo)) * sh;
    const x = (t: number) => x0 + ((t - t0) / TRACE_SECONDS) * w;
    for (let c = 0; c < strip.count; c++) {
      const values = traces.values[strip.from + c];
      ctx.strokeStyle = TRACE_COLOURS[c % TRACE_COLOURS.length];
      ctx.lineWidth = 1;
      ctx.beginPath();
      let started = false;
      for (let k = 0; k < traces.kept; k++) {
        const at = traces.index(k);
        const t = traces.times[at];
        if (t < t0) continue;
        if (started) ctx.lineTo(x(t), y(values[at]));
        else ctx.moveTo(x(t), y(values[at]));
        started = true;
      }
      ctx.stroke();
    }
  });
}
