/**
 * The evolution strategy of the paper's Table 1 as an ask/tell optimiser: tournament selection
 * (size 5), 2 children per parent by Gaussian mutation only (no recombination, because of
 * competing conventions), 10 % mutation probability, step size σ adapted by the 1/5 success
 * rule, elitist (μ+λ) reinsertion, termination when the running mean of the best stalls.
 *
 * References:
 * - I. Rechenberg, "Evolutionsstrategie: Optimierung technischer Systeme nach Prinzipien der
 *   biologischen Evolution", Frommann-Holzboog, 1973 — the 1/5 success rule.
 * - H.-P. Schwefel, "Numerical Optimization of Computer Models", Wiley, 1981 — (μ+λ) selection;
 *   the adaptation factor c ∈ [0.817, 1).
 * - evosax `MR15_GA` (R. T. Lange, "evosax: JAX-based evolution strategies", 2022) — the
 *   closest public ask/tell implementation: 1/5 rule on σ and elitist reinsertion.
 * - Marks et al., "Evolving autonomous locomotion of virtual characters" (this project's
 *   paper), §4.2 and Table 1.
 *
 * Differences from the literal Table 1: σ is clamped to bounds by default ('bounded'; 'paper'
 * is the literal rule) and reset to σ0 after `restartAfter` generations without a new best; a
 * gene's step is σ times its group's scale (`geneScales`: the app's are 0.3–2, network.ts) and
 * the gene is then clamped to its bounds (`geneBounds`); a child that drew no mutation gets one
 * (see `ask`). Table 1's "fitness rating: proportional" has no counterpart: a tournament uses only
 * the order of the fitnesses.
 *
 * All functions are pure: they return new states and never modify their arguments.
 */
import { restoreRng, type Rng } from '../random.ts';
import { assertEsConfig, expand, stepSizeRange } from './config.ts';
import type { EsAsk, EsConfig, EsMetrics, EsState, StopReason, Strategy } from './types.ts';

/** σ below this ends a run (only reachable with 'paper' or a tiny configured minimum). */
export const MIN_STEP_SIZE = 1e-10;

/** A failed evaluation (NaN, ±Infinity) ranks below every real fitness. */
function sanitize(f: number): number {
  return Number.isFinite(f) ? f : -Infinity;
}

/** Indices sorted by fitness descending; ties keep the lower index first. */
function rankOrder(fitness: ArrayLike<number>): number[] {
  const order = Array.from({ length: fitness.length }, (_, i) => i);
  order.sort((a, b) => (fitness[a] !== fitness[b] ? (fitness[a] > fitness[b] ? -1 : 1) : a - b));
  return order;
}

function checkGenome(g: Float32Array, numDims: number, what: string): void {
  if (!(g instanceof Float32Array) || g.length !== numDims) {
    throw new RangeError(`${what} must be a Float32Array of numDims = ${numDims} genes`);
  }
}

/**
 * The state for an already-evaluated initial population of μ genomes. The strategy takes over
 * the generator's stream (its state is copied), so pass a dedicated one, e.g. `rng.fork('es')`.
 */
export function initState(
  config: EsConfig,
  initialPopulation: Float32Array[],
  fitness: ArrayLike<number>,
  rng: Rng,
): EsState {
  assertEsConfig(config);
  const mu = config.populationSize;
  if (initialPopulation.length !== mu || fitness.length !== mu) {
    throw new RangeError(
      `initState: need populationSize = ${mu} genomes and fitness values, got ${initialPopulation.length} and ${fitness.length}`,
    );
  }
  initialPopulation.forEach((g, i) => checkGenome(g, config.numDims, `initialPopulation[${i}]`));
  const f = Float64Array.from(fitness, sanitize);
  const order = rankOrder(f);
  // Copies, rounded to float32 storage, so the caller's arrays stay theirs.
  const population = order.map((i) => Float32Array.from(initialPopulation[i]));
  const sorted = Float64Array.from(order, (i) => f[i]);
  const best = sorted[0];
  return {
    generation: 0,
    population,
    fitness: sorted,
    stepSize: config.initialStepSize,
    rng: rng.getState(),
    bestGenome: best > -Infinity ? population[0] : null,
    bestFitness: best,
    generationsSinceImprovement: 0,
    bestHistory: [best],
    evaluations: mu,
  };
}

/**
 * The parents scored anew (the fitness changed meaning: an assisting force faded, disturbed
 * trials began), re-ranked. The best so far and its history (the stall test's) restart from
 * them, since older scores were earned under other conditions.
 */
export function rescoreParents(state: EsState, fitness: ArrayLike<number>): EsState {
  if (fitness.length !== state.population.length) {
    throw new RangeError(`rescoreParents: need ${state.population.length} fitness values, got ${fitness.length}`);
  }
  const f = Float64Array.from(fitness, sanitize);
  const order = rankOrder(f);
  const population = order.map((i) => state.population[i]);
  const sorted = Float64Array.from(order, (i) => f[i]);
  return {
    ...state,
    population,
    fitness: sorted,
    bestGenome: sorted[0] > -Infinity ? population[0] : null,
    bestFitness: sorted[0],
    generationsSinceImprovement: 0,
    // The stall test compares windows of the best under one test only: the history restarts.
    bestHistory: [sorted[0]],
    evaluations: state.evaluations + f.length,
  };
}

/**
 * λ = μ offspring: ⌈μ / childrenPerParent⌉ tournaments, each winner mutated into
 * `childrenPerParent` children; the last winner's extra children are dropped so exactly μ remain.
 */
export function ask(config: EsConfig, state: EsState): EsAsk {
  const { populationSize: mu, numDims: n, tournamentSize, childrenPerParent } = config;
  const rng = restoreRng(state.rng);
  const scales = config.geneScales ? Float64Array.from(config.geneScales) : new Float64Array(n).fill(1);
  // Bounds rounded to float32 so that a clamped float32 gene never leaves them.
  const lower = config.geneBounds ? expand(config.geneBounds.lower, n)?.map(Math.fround) : undefined;
  const upper = config.geneBounds ? expand(config.geneBounds.upper, n)?.map(Math.fround) : undefined;
  const sigma = state.stepSize;

  const offspring: Float32Array[] = [];
  const parentIndex = new Int32Array(mu);
  while (offspring.length < mu) {
    // Tournament: draw with replacement; the higher fitness wins, a tie goes to the lower index.
    let winner = rng.int(mu);
    for (let k = 1; k < tournamentSize; k++) {
      const c = rng.int(mu);
      if (state.fitness[c] > state.fitness[winner] || (state.fitness[c] === state.fitness[winner] && c < winner)) {
        winner = c;
      }
    }
    const parent = state.population[winner];
    for (let j = 0; j < childrenPerParent && offspring.length < mu; j++) {
      const child = Float32Array.from(parent);
      let mutated = false;
      for (let i = 0; i < n; i++) {
        if (rng.next() < config.mutationProbability) {
          child[i] += sigma * scales[i] * rng.normal();
          mutated = true;
        }
      }
      // A child with no mutation is a clone: a wasted evaluation that can never succeed, so it
      // would bias the success rate down (with p = 0.1 and 5 genes, 59 % of children). Mutate
      // one uniformly chosen gene instead.
      if (!mutated) {
        const i = rng.int(n);
        child[i] += sigma * scales[i] * rng.normal();
      }
      if (lower && upper) {
        for (let i = 0; i < n; i++) child[i] = Math.min(upper[i], Math.max(lower[i], child[i]));
      }
      // Float32Array storage already rounds every gene to float32 (Math.fround) on write.
      parentIndex[offspring.length] = winner;
      offspring.push(child);
    }
  }
  return { offspring, parentIndex, state: { ...state, rng: rng.getState() } };
}

/**
 * Takes the evaluated offspring: 1/5 rule on σ, elitist (μ+λ) reinsertion, best-so-far,
 * restart. `state` is the one returned by `ask`; `parentIndex[i]` is the index of child i's
 * parent in `state.population`.
 */
export function tell(
  config: EsConfig,
  state: EsState,
  offspring: Float32Array[],
  parentIndex: ArrayLike<number>,
  fitness: ArrayLike<number>,
): { state: EsState; metrics: EsMetrics } {
  const mu = config.populationSize;
  const lambda = offspring.length;
  if (lambda < 1 || parentIndex.length !== lambda || fitness.length !== lambda) {
    throw new RangeError(
      `tell: need ≥ 1 offspring and as many parent indices and fitness values; got ${lambda}, ${parentIndex.length}, ${fitness.length}`,
    );
  }
  offspring.forEach((g, i) => checkGenome(g, config.numDims, `offspring[${i}]`));
  const childFitness = Float64Array.from(fitness, sanitize);

  // 1/5 success rule: a child succeeds when it beats its own parent.
  let successes = 0;
  for (let i = 0; i < lambda; i++) {
    const p = parentIndex[i];
    if (!Number.isInteger(p) || p < 0 || p >= state.population.length) {
      throw new RangeError(`tell: parentIndex[${i}] = ${p} is not an index into the population`);
    }
    if (childFitness[i] > state.fitness[p]) successes++;
  }
  const successRate = successes / lambda;
  const c = config.adaptFactor;
  let stepSize = state.stepSize;
  if (successRate > config.successTarget) stepSize /= c; // steps too cautious: widen
  else if (successRate < config.successTarget) stepSize *= c; // steps overshoot: narrow
  const [minStep, maxStep] = stepSizeRange(config);
  stepSize = Math.min(maxStep, Math.max(minStep, stepSize));

  // Elitist (μ+λ) reinsertion: parents come first in the pool, so ties keep parents.
  const poolFitness = new Float64Array(state.population.length + lambda);
  poolFitness.set(state.fitness);
  poolFitness.set(childFitness, state.population.length);
  const pool = [...state.population, ...offspring.map((g) => Float32Array.from(g))];
  const keep = rankOrder(poolFitness).slice(0, mu);
  const population = keep.map((i) => pool[i]);
  const newFitness = Float64Array.from(keep, (i) => poolFitness[i]);

  let { bestGenome, bestFitness, generationsSinceImprovement } = state;
  if (newFitness[0] > bestFitness) {
    bestGenome = population[0];
    bestFitness = newFitness[0];
    generationsSinceImprovement = 0;
  } else {
    generationsSinceImprovement++;
  }
  let restarted = false;
  if (config.restartAfter > 0 && generationsSinceImprovement >= config.restartAfter) {
    // Stuck: σ has probably shrunk to the floor; re-expand it to look further afield.
    stepSize = config.initialStepSize;
    generationsSinceImprovement = 0;
    restarted = true;
  }

  let sum = 0;
  let count = 0;
  for (const f of newFitness) {
    if (f > -Infinity) {
      sum += f;
      count++;
    }
  }
  const generation = state.generation + 1;
  const next: EsState = {
    generation,
    population,
    fitness: newFitness,
    stepSize,
    rng: state.rng,
    bestGenome,
    bestFitness,
    generationsSinceImprovement,
    bestHistory: [...state.bestHistory, bestFitness],
    evaluations: state.evaluations + lambda,
  };
  const metrics: EsMetrics = {
    generation,
    best: bestFitness,
    mean: count > 0 ? sum / count : NaN,
    stepSize,
    successRate,
    restarted,
  };
  return { state: next, metrics };
}

function mean(values: number[]): number {
  return values.reduce((a, b) => a + b, 0) / values.length;
}

/** The termination criteria that hold now, empty while the run should go on. */
export function stop(config: EsConfig, state: EsState): StopReason[] {
  const reasons: StopReason[] = [];
  if (state.generation >= config.maxGenerations) {
    reasons.push({ reason: 'maxGenerations', message: `reached maxGenerations = ${config.maxGenerations}` });
  }
  const w = config.stallWindow;
  const h = state.bestHistory;
  if (h.length >= 2 * w) {
    const recent = mean(h.slice(-w));
    const previous = mean(h.slice(-2 * w, -w));
    // Best-so-far never decreases, so the rise is ≥ 0; -Infinity means no finite fitness yet.
    // With a tolerance of 0 only a run that never had a finite fitness counts as stalled.
    const stalled =
      recent === -Infinity ||
      (previous > -Infinity && recent - previous < config.stallTolerance * Math.max(Math.abs(previous), Math.abs(recent), 1e-12));
    if (stalled) {
      reasons.push({
        reason: 'stalled',
        message: `running mean of the best fitness over ${w} generations rose from ${previous} to ${recent}, less than ${config.stallTolerance} of its magnitude`,
      });
    }
  }
  if (state.stepSize < MIN_STEP_SIZE) {
    reasons.push({ reason: 'stepSize', message: `step size ${state.stepSize} fell below ${MIN_STEP_SIZE}` });
  }
  return reasons;
}

/** The strategy behind the common interface. */
export const paperEs: Strategy<EsConfig, EsState, EsAsk, EsMetrics> = {
  name: 'paper-es',
  init: initState,
  ask,
  tell: (config, state, asked, fitness) => tell(config, state, asked.offspring, asked.parentIndex, fitness),
  stop,
};
