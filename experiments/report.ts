/**
 * The results table (markdown) and the plots (SVG, through Vega-Lite) from the run records.
 */
import * as vega from 'vega';
import { compile, type TopLevelSpec } from 'vega-lite';
import { gaitName, type Footfall } from '../src/sim/assess.ts';
import type { RunPlan, RunRecord } from './run-one.ts';
import { VARIANTS } from './variants.ts';

export function median(xs: readonly number[]): number {
  if (xs.length === 0) return NaN;
  const s = [...xs].sort((a, b) => a - b);
  const m = Math.floor(s.length / 2);
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

const fmt = (x: number, digits = 2) => (Number.isFinite(x) ? x.toFixed(digits) : '–');

export interface Cell {
  character: string;
  variant: string;
  runs: RunRecord[];
}

export function groupCells(records: readonly RunRecord[]): Cell[] {
  const cells = new Map<string, Cell>();
  for (const r of records) {
    const key = `${r.plan.character}|${r.plan.variant}`;
    if (!cells.has(key)) cells.set(key, { character: r.plan.character, variant: r.plan.variant, runs: [] });
    cells.get(key)!.runs.push(r);
  }
  const order = (c: Cell) => VARIANTS.findIndex((v) => v.id === c.variant);
  const chars = ['monoped', 'biped', 'quadruped'];
  return [...cells.values()].sort((a, b) => chars.indexOf(a.character) - chars.indexOf(b.character) || order(a) - order(b));
}

/** How many of `runs` make each gait (gaitName), most first: "walk (2), run (1), hop (1)"; – for none. */
export function gaitCounts(runs: readonly RunRecord[], footfalls: ReadonlyMap<RunRecord, Footfall>): string {
  const counts = new Map<string, number>();
  for (const r of runs) {
    const f = footfalls.get(r);
    const name = f ? gaitName(f) : 'unknown';
    counts.set(name, (counts.get(name) ?? 0) + 1);
  }
  return [...counts].sort((a, b) => b[1] - a[1]).map(([name, n]) => `${name} (${n})`).join(', ') || '–';
}

/** The summary table: one row per character × variant. */
export function summaryTable(records: readonly RunRecord[], footfalls: ReadonlyMap<RunRecord, Footfall> = new Map()): string {
  const rows = [
    "| character | variant | success | the successes' gaits | median distance (m) | median generations to success | … to all but robustness | median wall time (s) | what the paper saw |",
    '|---|---|---|---|---|---|---|---|---|',
  ];
  for (const cell of groupCells(records)) {
    const v = VARIANTS.find((x) => x.id === cell.variant)!;
    const ok = cell.runs.filter((r) => r.final.success).length;
    const reached = cell.runs.map((r) => r.successAt).filter((g): g is number => g !== null);
    const nominal = cell.runs.map((r) => r.nominalAt ?? null).filter((g): g is number => g !== null);
    rows.push(
      `| ${cell.character} | ${v.label} | ${ok}/${cell.runs.length} | ${gaitCounts(cell.runs.filter((r) => r.final.success), footfalls)} | ${fmt(median(cell.runs.map((r) => r.final.distance)))} | ` +
        `${reached.length ? `${median(reached)} (${reached.length} reached)` : '–'} | ${nominal.length ? `${median(nominal)} (${nominal.length} reached)` : '–'} | ${fmt(median(cell.runs.map((r) => r.stats.wallSeconds)), 0)} | ${v.paper[cell.character] || 'not tried'} |`,
    );
  }
  return rows.join('\n');
}

/** Every run: its seed and how its best individual fared against each criterion. */
export function runTable(records: readonly RunRecord[], footfalls: ReadonlyMap<RunRecord, Footfall> = new Map()): string {
  const rows = [
    '| character | variant | seed | generations | wall (s) | distance (m) | heading (°) | period (s) | touchdowns | longest gap (s) | gait (duty factors; flight) | penalty-free | disturbed starts ≥ 3 m | exploit signs | success (at gen.) | commit |',
    '|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|',
  ];
  for (const cell of groupCells(records)) {
    for (const r of [...cell.runs].sort((a, b) => a.plan.seed - b.plan.seed)) {
      const f = r.final;
      const feet = footfalls.get(r);
      const gait = feet ? `${gaitName(feet)} (${feet.dutyFactors.map((d) => fmt(d)).join('/')}; ${fmt(feet.flight)})` : '–';
      rows.push(
        `| ${cell.character} | ${cell.variant} | ${r.plan.seed} | ${r.history.length - 1} | ${fmt(r.stats.wallSeconds, 0)} | ${fmt(f.distance)} | ${fmt(f.headingError, 1)} | ${fmt(f.period)} | ` +
          `${f.touchdowns} | ${fmt(f.maxGap)} | ${gait} | ${f.noPenalty ? 'yes' : f.fell ? 'no (fell)' : 'no'} | ${f.perturbed.filter((d) => d >= 3).length}/${f.perturbed.length} | ${f.exploits?.length ? f.exploits.join('; ') : 'none'} | ` +
          `${f.success ? 'yes' : 'no'}${r.successAt !== null ? ` (${r.successAt})` : ''} | ${r.commit ?? 'unknown'} |`,
      );
    }
  }
  return rows.join('\n');
}

/**
 * The commits the runs were made at, with how many each: a table is made over several
 * invocations (and sessions), each run kept at the commit it was computed at.
 */
export function provenance(records: readonly RunRecord[]): string {
  const counts = new Map<string, number>();
  for (const { commit = 'unknown' } of records) counts.set(commit, (counts.get(commit) ?? 0) + 1);
  const parts = [...counts].map(([commit, n]) => `${commit} (${n} run${n === 1 ? '' : 's'})`);
  return `The runs were made at commit${parts.length === 1 ? '' : 's'} ${parts.join(', ')}.`;
}

/** The runs of a table not made yet, by character × variant: "Not yet made: monoped × cpg0 (seeds 1–5), …." */
export function notYetMade(plans: readonly RunPlan[]): string {
  if (plans.length === 0) return '';
  const cells = new Map<string, number[]>();
  for (const p of plans) {
    const key = `${p.character} × ${p.variant}`;
    cells.set(key, [...(cells.get(key) ?? []), p.seed]);
  }
  const parts = [...cells].map(([cell, seeds]) => `${cell} (${seeds.length === 1 ? 'seed' : 'seeds'} ${seedRanges(seeds)})`);
  return `Not yet made, ${plans.length} run${plans.length === 1 ? '' : 's'}: ${parts.join(', ')}.`;
}

/** 1, 2, 3, 5 → "1–3, 5". */
function seedRanges(seeds: readonly number[]): string {
  const s = [...seeds].sort((a, b) => a - b);
  const ranges: string[] = [];
  for (let i = 0; i < s.length; ) {
    let j = i;
    while (j + 1 < s.length && s[j + 1] === s[j] + 1) j++;
    ranges.push(j > i ? `${s[i]}–${s[j]}` : `${s[i]}`);
    i = j + 1;
  }
  return ranges.join(', ');
}

/** Best fitness per generation, median and min–max over seeds, one panel per variant. */
export async function fitnessPlot(character: string, records: readonly RunRecord[]): Promise<string> {
  const values: { variant: string; generation: number; median: number; lo: number; hi: number }[] = [];
  for (const cell of groupCells(records).filter((c) => c.character === character)) {
    const label = VARIANTS.find((v) => v.id === cell.variant)!.label;
    const longest = Math.max(...cell.runs.map((r) => r.history.length));
    for (let g = 0; g < longest; g++) {
      // A run that stopped early keeps its last best.
      const bests = cell.runs.map((r) => r.history[Math.min(g, r.history.length - 1)].best).filter(Number.isFinite);
      if (bests.length) values.push({ variant: label, generation: g, median: median(bests), lo: Math.min(...bests), hi: Math.max(...bests) });
    }
  }
  const spec: TopLevelSpec = {
    $schema: 'https://vega.github.io/schema/vega-lite/v6.json',
    title: `${character}: best fitness per generation (median, band = min–max over seeds)`,
    data: { values },
    facet: { field: 'variant', type: 'nominal', title: null, sort: VARIANTS.map((v) => v.label) },
    columns: 4,
    spec: {
      width: 200,
      height: 130,
      layer: [
        { mark: { type: 'area', opacity: 0.25 }, encoding: { x: { field: 'generation', type: 'quantitative' }, y: { field: 'lo', type: 'quantitative', title: 'best fitness' }, y2: { field: 'hi' } } },
        { mark: { type: 'line' }, encoding: { x: { field: 'generation', type: 'quantitative' }, y: { field: 'median', type: 'quantitative' } } },
      ],
    },
    resolve: { scale: { y: 'independent' } },
  };
  const view = new vega.View(vega.parse(compile(spec).spec), { renderer: 'none' });
  const svg = await view.toSVG();
  view.finalize();
  return svg;
}
