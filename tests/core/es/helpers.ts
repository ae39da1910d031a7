import { createRng } from '../../../src/core/random.ts';
import { ask, initState, tell, type EsConfig, type EsMetrics, type EsState } from '../../../src/core/es/index.ts';

export type Fitness = (genome: Float32Array) => number;

/** Maximise -||x||². */
export const sphere: Fitness = (g) => -g.reduce((a, x) => a + x * x, 0);

export const constant: Fitness = () => 0;

/** μ copies of a genome with every gene `value`, evaluated, with generator seed `seed`. */
export function startAt(config: EsConfig, value: number, f: Fitness, seed = 1): EsState {
  const population = Array.from({ length: config.populationSize }, () => new Float32Array(config.numDims).fill(value));
  return initState(config, population, population.map(f), createRng(seed));
}

/** Runs `generations` ask/tell rounds; `each` sees every state and metrics. */
export function evolve(
  config: EsConfig,
  state: EsState,
  f: Fitness,
  generations: number,
  each?: (state: EsState, metrics: EsMetrics) => void,
): EsState {
  for (let g = 0; g < generations; g++) {
    const asked = ask(config, state);
    const told = tell(config, asked.state, asked.offspring, asked.parentIndex, asked.offspring.map(f));
    state = told.state;
    each?.(state, told.metrics);
  }
  return state;
}
