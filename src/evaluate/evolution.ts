/**
 * The headless loop of the paper: initial oscillating CPGs, then ask → evaluate → tell until a
 * stop reason holds. Used by the CLI and the app alike; the evaluator decides where episodes run.
 * Only the strategy draws random numbers, from generators forked off the run's seed.
 */
import type { CharacterSpec } from '../core/character.ts';
import type { FitnessTerms } from '../core/fitness.ts';
import { ask, initState, makeEsConfig, randomPopulation, stop, tell, type EsConfig, type EsState, type StopReason } from '../core/es/index.ts';
import { centerCrossingGenome } from '../core/init.ts';
import { geneBounds, type NetworkShape } from '../core/network.ts';
import { createRng } from '../core/random.ts';
import type { Settings } from '../core/settings.ts';
import { characterShape } from '../sim/sensors.ts';
import type { Evaluation, Evaluator } from './types.ts';

export interface GenerationRecord {
  generation: number;
  best: number;
  mean: number;
  sigma: number;
}

export interface Best {
  genome: Float32Array;
  fitness: number;
  terms: FitnessTerms;
}

export interface Progress extends GenerationRecord {
  evaluations: number;
  physicsSteps: number;
  wallSeconds: number;
  /** Individuals whose evaluation failed this generation. */
  failed: number;
  best: number;
  bestSoFar: Best;
}

export interface EvolutionResult {
  settings: Settings;
  shape: NetworkShape;
  history: GenerationRecord[];
  best: Best;
  stopReasons: RunStopReason[];
  stats: { evaluations: number; physicsSteps: number; wallSeconds: number };
  state: EsState;
}

/** Why a run ended: the strategy's reasons, or the user's. */
export type RunStopReason = StopReason | { reason: 'aborted'; message: string };

export interface EvolveOptions {
  onGeneration?: (progress: Progress) => void;
  /** Aborting stops after the generation in flight. */
  signal?: AbortSignal;
}

/** The strategy's configuration for these settings. */
export function esConfigFor(settings: Settings, spec: CharacterSpec, shape: NetworkShape): EsConfig {
  const e = settings.evolution;
  const { lower, upper, scales } = geneBounds(shape);
  return makeEsConfig({
    numDims: lower.length,
    populationSize: e.populationSize || spec.defaultPopulation,
    tournamentSize: e.tournamentSize,
    childrenPerParent: e.childrenPerParent,
    mutationProbability: e.mutationProbability,
    initialStepSize: e.initialStepSize,
    stepSizeBounds: [e.minStepSize, e.maxStepSize],
    stepSizeRule: e.stepSizeRule,
    restartAfter: e.restartAfter,
    maxGenerations: e.maxGenerations,
    stallWindow: e.stallWindow,
    geneScales: scales,
    geneBounds: { lower, upper },
  });
}

/** The initial population: oscillating center-crossing CPGs, or uniform random genes. */
export function initialPopulation(settings: Settings, shape: NetworkShape, config: EsConfig): Float32Array[] {
  const rng = createRng(settings.seed).fork('init');
  if (settings.controller.init === 'random') {
    const { lower, upper } = geneBounds(shape);
    return randomPopulation(config.populationSize, config.numDims, lower, upper, rng);
  }
  return Array.from({ length: config.populationSize }, () => centerCrossingGenome(shape, rng, { targetPeriod: settings.controller.cpgPeriod }));
}

/** Evolves a controller for `spec` (the character that `settings.character` names). */
export async function evolve(settings: Settings, spec: CharacterSpec, evaluator: Evaluator, options: EvolveOptions = {}): Promise<EvolutionResult> {
  if (spec.id !== settings.character) throw new Error(`settings are for '${settings.character}', the character given is '${spec.id}'`);
  const started = performance.now();
  const shape = characterShape(spec, settings.controller.neurons);
  const config = esConfigFor(settings, spec, shape);
  let evaluations = 0;
  let physicsSteps = 0;
  const run = async (genomes: Float32Array[]) => {
    const results = await evaluator.evaluate(settings, genomes.map((genome, id) => ({ id, genome })));
    evaluations += results.length;
    for (const r of results) physicsSteps += r.terms.physicsSteps;
    return results;
  };

  const population = initialPopulation(settings, shape, config);
  const first = await run(population);
  let state = initState(config, population, first.map((r) => r.fitness), createRng(settings.seed).fork('es'));
  let best = bestOf(population, first) ?? { genome: population[0], fitness: NaN, terms: first[0].terms };
  const history: GenerationRecord[] = [record(state, first)];
  const report = (results: Evaluation[]) =>
    options.onGeneration?.({
      ...history[history.length - 1],
      evaluations,
      physicsSteps,
      wallSeconds: (performance.now() - started) / 1000,
      failed: results.filter((r) => r.failed).length,
      bestSoFar: best,
    });
  report(first);

  let reasons: RunStopReason[] = stop(config, state);
  while (reasons.length === 0 && !options.signal?.aborted) {
    const asked = ask(config, state);
    const results = await run(asked.offspring);
    const told = tell(config, asked.state, asked.offspring, asked.parentIndex, results.map((r) => r.fitness));
    state = told.state;
    const challenger = bestOf(asked.offspring, results);
    if (challenger && !(challenger.fitness <= best.fitness)) best = challenger;
    history.push({ generation: told.metrics.generation, best: state.bestFitness, mean: told.metrics.mean, sigma: state.stepSize });
    report(results);
    reasons = stop(config, state);
  }
  if (options.signal?.aborted) reasons = [...reasons, { reason: 'aborted', message: 'stopped by the user' }];
  return {
    settings,
    shape,
    history,
    best,
    stopReasons: reasons,
    stats: { evaluations, physicsSteps, wallSeconds: (performance.now() - started) / 1000 },
    state,
  };
}

function bestOf(genomes: Float32Array[], results: Evaluation[]): Best | undefined {
  let at = -1;
  for (let i = 0; i < results.length; i++) {
    const f = results[i].fitness;
    if (Number.isFinite(f) && (at < 0 || f > results[at].fitness)) at = i;
  }
  return at < 0 ? undefined : { genome: genomes[at], fitness: results[at].fitness, terms: results[at].terms };
}

function record(state: EsState, results: Evaluation[]): GenerationRecord {
  const finite = results.map((r) => r.fitness).filter(Number.isFinite);
  const mean = finite.length ? finite.reduce((a, b) => a + b, 0) / finite.length : NaN;
  return { generation: state.generation, best: state.bestFitness, mean, sigma: state.stepSize };
}
