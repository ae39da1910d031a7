export type { EsAsk, EsConfig, EsMetrics, EsState, StopReason, StopReasonKey, Strategy } from './types.ts';
export {
  ES_DEFAULTS,
  PAPER_STEP_SIZE_BOUNDS,
  assertEsConfig,
  defaultPopulationSize,
  makeEsConfig,
  stepSizeRange,
  validateEsConfig,
} from './config.ts';
export { MIN_STEP_SIZE, ask, initState, paperEs, rescoreParents, stop, tell } from './paperEs.ts';
export { populationAround, randomPopulation } from './population.ts';
export { esStateFromJSON, esStateToJSON, type EsStateJSON } from './serialise.ts';
