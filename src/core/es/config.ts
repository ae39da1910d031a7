/** Defaults and validation of `EsConfig`. */
import type { EsConfig } from './types.ts';

/** σ is kept in this range in 'paper' mode: the literal 1/5 rule, guarded only against 0. */
export const PAPER_STEP_SIZE_BOUNDS: readonly [number, number] = [1e-12, Infinity];

/**
 * Population proportional to the dimension, as in the paper (§4.2): 62 and 93 genes → 100,
 * 206 → 250. Rule: 1.2·numDims rounded to a multiple of 50, at least 100. The strategy's
 * default where no size is given; the app and the CLI start from each character's own
 * `defaultPopulation` (the paper's figures) instead.
 */
export function defaultPopulationSize(numDims: number): number {
  return Math.max(100, 50 * Math.round((1.2 * numDims) / 50));
}

export const ES_DEFAULTS = {
  tournamentSize: 5,
  childrenPerParent: 2,
  mutationProbability: 0.1,
  initialStepSize: 0.1,
  stepSizeBounds: [0.05, 1.0] as [number, number],
  successTarget: 0.2,
  adaptFactor: 0.85,
  stepSizeRule: 'bounded' as const,
  restartAfter: 25,
  stallWindow: 20,
  stallTolerance: 1e-3,
  maxGenerations: 500,
} satisfies Partial<EsConfig>;

/** A full configuration from `numDims` and any overrides; throws if the result is invalid. */
export function makeEsConfig(options: Partial<EsConfig> & { numDims: number }): EsConfig {
  const config: EsConfig = {
    ...ES_DEFAULTS,
    populationSize: defaultPopulationSize(options.numDims),
    ...options,
    stepSizeBounds: [...(options.stepSizeBounds ?? ES_DEFAULTS.stepSizeBounds)],
  };
  assertEsConfig(config);
  return config;
}

/** The σ range that applies under the configured rule. */
export function stepSizeRange(config: EsConfig): readonly [number, number] {
  return config.stepSizeRule === 'paper' ? PAPER_STEP_SIZE_BOUNDS : config.stepSizeBounds;
}

/** Throws a RangeError listing every invalid field. */
export function assertEsConfig(config: EsConfig): void {
  const problems = validateEsConfig(config);
  if (problems.length > 0) throw new RangeError(`invalid EsConfig: ${problems.join('; ')}`);
}

/** Readable problems with a configuration, each naming the field and its allowed range; [] if valid. */
export function validateEsConfig(c: EsConfig): string[] {
  const problems: string[] = [];
  const int = (name: keyof EsConfig, min: number) => {
    const v = c[name];
    if (typeof v !== 'number' || !Number.isInteger(v) || v < min) {
      problems.push(`${name} must be an integer ≥ ${min}, got ${String(v)}`);
    }
  };
  const open01 = (name: keyof EsConfig, closedAbove = false) => {
    const v = c[name];
    if (typeof v !== 'number' || !(v > 0 && (closedAbove ? v <= 1 : v < 1))) {
      problems.push(`${name} must be in (0, 1${closedAbove ? ']' : ')'}, got ${String(v)}`);
    }
  };
  int('populationSize', 2);
  int('numDims', 1);
  int('tournamentSize', 1);
  int('childrenPerParent', 1);
  int('restartAfter', 0);
  int('stallWindow', 1);
  int('maxGenerations', 1);
  open01('mutationProbability', true);
  open01('successTarget');
  open01('adaptFactor');
  if (c.stepSizeRule !== 'bounded' && c.stepSizeRule !== 'paper') {
    problems.push(`stepSizeRule must be 'bounded' or 'paper', got ${String(c.stepSizeRule)}`);
  }
  const b = c.stepSizeBounds;
  const boundsOk = Array.isArray(b) && b.length === 2 && Number.isFinite(b[0]) && b[0] > 0 && b[1] >= b[0];
  if (!boundsOk) {
    problems.push(`stepSizeBounds must be [min, max] with 0 < min ≤ max (max may be Infinity), got ${String(b)}`);
  }
  const s0 = c.initialStepSize;
  if (!(Number.isFinite(s0) && s0 > 0)) {
    problems.push(`initialStepSize must be a finite number > 0, got ${String(s0)}`);
  } else if (boundsOk && c.stepSizeRule === 'bounded' && (s0 < b[0] || s0 > b[1])) {
    problems.push(`initialStepSize must lie within stepSizeBounds [${b[0]}, ${b[1]}], got ${s0}`);
  }
  if (!(Number.isFinite(c.stallTolerance) && c.stallTolerance >= 0)) {
    problems.push(`stallTolerance must be a finite number ≥ 0, got ${String(c.stallTolerance)}`);
  }
  const n = c.numDims;
  if (c.geneScales !== undefined) {
    const s = c.geneScales;
    if (s.length !== n) problems.push(`geneScales must have numDims = ${n} entries, got ${s.length}`);
    else if (!Array.from(s).every((v) => Number.isFinite(v) && v >= 0)) {
      problems.push('geneScales entries must be finite numbers ≥ 0');
    }
  }
  if (c.geneBounds !== undefined) {
    const lower = expand(c.geneBounds.lower, n);
    const upper = expand(c.geneBounds.upper, n);
    if (!lower || !upper) {
      problems.push(`geneBounds.lower and .upper must each be a number or have numDims = ${n} entries`);
    } else {
      for (let i = 0; i < n; i++) {
        if (Number.isNaN(lower[i]) || Number.isNaN(upper[i]) || !(lower[i] <= upper[i])) {
          problems.push(`geneBounds must satisfy lower ≤ upper for every gene; gene ${i} has [${lower[i]}, ${upper[i]}]`);
          break;
        }
      }
    }
  }
  return problems;
}

/** A per-gene array from a number or an array of the right length; null if the length is wrong. */
export function expand(v: number | ArrayLike<number>, n: number): Float64Array | null {
  if (typeof v === 'number') return new Float64Array(n).fill(v);
  return v.length === n ? Float64Array.from(v) : null;
}
