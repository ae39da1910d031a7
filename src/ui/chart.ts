/**
 * The fitness chart: per generation the best and the mean fitness (left axis) and the step
 * size σ (right axis), drawn by uPlot. Failed or missing values are gaps.
 */
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { GenerationRecord } from '../evaluate/evolution.ts';

const WIDTH = 350;
const HEIGHT = 130;

export class FitnessChart {
  private readonly plot: uPlot;
  private drawn: readonly GenerationRecord[] | undefined;

  constructor(private readonly container: HTMLElement) {
    const title = document.createElement('div');
    title.className = 'title';
    title.textContent = 'fitness per generation';
    container.append(title);
    this.plot = new uPlot(
      {
        width: WIDTH,
        height: HEIGHT,
        cursor: { drag: { x: false, y: false } },
        legend: { live: false },
        scales: { x: { time: false }, sigma: { auto: true } },
        // For tests: the generations the x axis spans, once uPlot has set it (it does so after setData returns).
        hooks: { setScale: [(u, key) => key === 'x' && (container.dataset.generations = `${u.scales.x.min}–${u.scales.x.max}`)] },
        axes: [
          { size: 28, font: '11px system-ui', ticks: { size: 4 }, incrs: [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000] },
          { size: 44, font: '11px system-ui', ticks: { size: 4 } },
          { scale: 'sigma', side: 1, size: 40, font: '11px system-ui', grid: { show: false }, ticks: { size: 4 } },
        ],
        series: [
          { label: 'generation' },
          { label: 'best', stroke: '#1f6fd6', width: 2 },
          { label: 'mean', stroke: '#e08a1e', width: 1.5 },
          { label: 'σ', stroke: '#6a737d', width: 1, dash: [4, 3], scale: 'sigma' },
        ],
      },
      [[], [], [], []],
      container,
    );
    container.dataset.points = '0';
  }

  /** Redraws when the history changed. */
  update(history: readonly GenerationRecord[]): void {
    if (history === this.drawn) return;
    this.drawn = history;
    const finite = (v: number): number | null => (Number.isFinite(v) ? v : null);
    this.plot.setData([history.map((h) => h.generation), history.map((h) => finite(h.best)), history.map((h) => finite(h.mean)), history.map((h) => finite(h.sigma))]);
    // With no data uPlot keeps the scales it had: an empty chart showed the last run's generations.
    if (history.length === 0) for (const scale of ['x', 'y', 'sigma']) this.plot.setScale(scale, { min: 0, max: 1 });
    this.container.dataset.points = String(history.length);
  }

  dispose(): void {
    this.plot.destroy();
  }
}
