/** Summaries of repeated measurements: median with min–max. Pure, browser-safe. */

export interface Summary {
  median: number;
  min: number;
  max: number;
  /** Number of repetitions summarised. */
  n: number;
}

export function summarise(values: readonly number[]): Summary {
  if (values.length === 0) return { median: NaN, min: NaN, max: NaN, n: 0 };
  const sorted = [...values].sort((a, b) => a - b);
  const mid = sorted.length >> 1;
  const median = sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
  return { median, min: sorted[0], max: sorted[sorted.length - 1], n: sorted.length };
}

/** `x` with three significant digits and a k/M suffix where large: 41.2k, 1.23M, 0.842. */
export function fmt(x: number, digits = 3): string {
  if (!Number.isFinite(x)) return '–';
  const a = Math.abs(x);
  if (a >= 1e6) return `${(x / 1e6).toPrecision(digits)}M`;
  if (a >= 1e4) return `${(x / 1e3).toPrecision(digits)}k`;
  if (a >= 1) return x.toFixed(Math.max(0, digits - 1 - Math.floor(Math.log10(a))));
  return x.toPrecision(digits);
}

/** "median [min–max]". */
export function fmtSummary(s: Summary, digits = 3): string {
  if (s.n === 0) return '–';
  return `${fmt(s.median, digits)} [${fmt(s.min, digits)}–${fmt(s.max, digits)}]`;
}

/** "0.87 ✓ (≥ 0.64)" and the like: a measured value next to its target, never asserted. */
export function fmtTarget(value: number, op: '≥' | '≤', target: number, digits = 3): string {
  if (!Number.isFinite(value)) return `– (${op} ${target})`;
  const ok = op === '≥' ? value >= target : value <= target;
  return `${fmt(value, digits)} ${ok ? '✓' : '✗'} (${op} ${target})`;
}

/** Whether a measured value meets its target; null when it was not measured. */
export function meets(value: number, op: '≥' | '≤', target: number): boolean | null {
  if (!Number.isFinite(value)) return null;
  return op === '≥' ? value >= target : value <= target;
}
