/**
 * "Evolve from here": a run whose first population is built around a given genome (the first
 * individual is that genome itself, the others mutate every gene by N(0, (σ0·scale)²) within
 * the gene bounds), evaluated, then handed to `EvolutionRun.resume` as generation 0. It is a
 * single start, whatever `starts` says.
 */
import type { CharacterSpec } from '../core/character.ts';
import { initState, populationAround } from '../core/es/index.ts';
import { geneBounds } from '../core/network.ts';
import { createRng } from '../core/random.ts';
import type { Settings } from '../core/settings.ts';
import { conditionsAt, EvolutionRun, esConfigFor, evaluationSettingsAt, type Best } from '../evaluate/evolution.ts';
import type { Evaluator } from '../evaluate/types.ts';
import { controllerShape } from '../sim/sensors.ts';

export async function runAround(center: Float32Array, settings: Settings, spec: CharacterSpec, evaluator: Evaluator): Promise<EvolutionRun> {
  const shape = controllerShape(spec, settings.controller);
  const config = esConfigFor(settings, spec, shape);
  const { lower, upper, scales } = geneBounds(shape);
  const spread = Float64Array.from(scales, (s) => s * config.initialStepSize);
  const population = populationAround(center, config.populationSize, spread, createRng(settings.seed).fork('around'));
  for (const g of population) for (let i = 0; i < g.length; i++) g[i] = Math.min(upper[i], Math.max(lower[i], g[i]));

  const started = performance.now();
  // Generation 0 under its own conditions, as EvolutionRun.start evaluates it.
  const results = await evaluator.evaluate(evaluationSettingsAt(settings, 0), population.map((genome, id) => ({ id, genome })), conditionsAt(settings, 0));
  const wallSeconds = (performance.now() - started) / 1000;
  const state = initState(config, population, results.map((r) => r.fitness), createRng(settings.seed).fork('es'));

  let at = -1;
  results.forEach((r, i) => {
    if (Number.isFinite(r.fitness) && (at < 0 || r.fitness > results[at].fitness)) at = i;
  });
  const best: Best = at < 0 ? { genome: population[0], fitness: NaN, terms: results[0].terms } : { genome: population[at], fitness: results[at].fitness, terms: results[at].terms };
  const finite = results.map((r) => r.fitness).filter(Number.isFinite);
  const mean = finite.length ? finite.reduce((a, b) => a + b, 0) / finite.length : NaN;
  const physicsSteps = results.reduce((n, r) => n + r.steps, 0);
  return EvolutionRun.resume(
    {
      // One start: the population is this one, built around the genome.
      settings: { ...settings, evolution: { ...settings.evolution, starts: 1 } },
      state,
      history: [{ generation: 0, best: state.bestFitness, mean, sigma: state.stepSize }],
      best,
      stats: { evaluations: results.length, physicsSteps, wallSeconds },
    },
    spec,
    evaluator,
  );
}
