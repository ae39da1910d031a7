/**
 * `EsState` ⇄ plain JSON, so a run can be saved and resumed exactly. Typed arrays become
 * number arrays (float32 and float64 values print and parse back exactly); JSON has no
 * -Infinity, so non-finite numbers are written as the strings 'Infinity', '-Infinity', 'NaN'.
 */
import { checkRngState } from '../random.ts';
import type { EsState } from './types.ts';

type JsonNumber = number | 'Infinity' | '-Infinity' | 'NaN';

export interface EsStateJSON {
  generation: number;
  population: number[][];
  fitness: JsonNumber[];
  stepSize: JsonNumber;
  rng: number[];
  bestGenome: number[] | null;
  bestFitness: JsonNumber;
  generationsSinceImprovement: number;
  bestHistory: JsonNumber[];
  evaluations: number;
}

function encode(x: number): JsonNumber {
  return Number.isFinite(x) ? x : (String(x) as JsonNumber);
}

function decode(x: unknown, field: string): number {
  if (typeof x === 'number') return x;
  if (x === 'Infinity' || x === '-Infinity' || x === 'NaN') return Number(x);
  throw new RangeError(`EsState JSON: ${field} must be a number, got ${JSON.stringify(x)}`);
}

function numbers(x: unknown, field: string): number[] {
  if (!Array.isArray(x)) throw new RangeError(`EsState JSON: ${field} must be an array`);
  return x.map((v, i) => decode(v, `${field}[${i}]`));
}

function count(x: unknown, field: string): number {
  if (typeof x !== 'number' || !Number.isInteger(x) || x < 0) {
    throw new RangeError(`EsState JSON: ${field} must be an integer ≥ 0, got ${JSON.stringify(x)}`);
  }
  return x;
}

export function esStateToJSON(state: EsState): EsStateJSON {
  return {
    generation: state.generation,
    population: state.population.map((g) => Array.from(g)),
    fitness: Array.from(state.fitness, encode),
    stepSize: encode(state.stepSize),
    rng: [...state.rng],
    bestGenome: state.bestGenome ? Array.from(state.bestGenome) : null,
    bestFitness: encode(state.bestFitness),
    generationsSinceImprovement: state.generationsSinceImprovement,
    bestHistory: state.bestHistory.map(encode),
    evaluations: state.evaluations,
  };
}

/** Parses what `esStateToJSON` wrote (e.g. after `JSON.parse`); throws a readable RangeError. */
export function esStateFromJSON(json: unknown): EsState {
  if (typeof json !== 'object' || json === null) throw new RangeError('EsState JSON: expected an object');
  const j = json as Record<string, unknown>;
  if (!Array.isArray(j.population) || j.population.length === 0) {
    throw new RangeError('EsState JSON: population must be a non-empty array');
  }
  const population = j.population.map((g, i) => Float32Array.from(numbers(g, `population[${i}]`)));
  const fitness = Float64Array.from(numbers(j.fitness, 'fitness'));
  if (fitness.length !== population.length) {
    throw new RangeError('EsState JSON: fitness must have one value per genome');
  }
  const rngProblem = checkRngState(j.rng);
  if (rngProblem) throw new RangeError(`EsState JSON: ${rngProblem}`);
  return {
    generation: count(j.generation, 'generation'),
    population,
    fitness,
    stepSize: decode(j.stepSize, 'stepSize'),
    rng: [...(j.rng as number[])],
    bestGenome: j.bestGenome === null ? null : Float32Array.from(numbers(j.bestGenome, 'bestGenome')),
    bestFitness: decode(j.bestFitness, 'bestFitness'),
    generationsSinceImprovement: count(j.generationsSinceImprovement, 'generationsSinceImprovement'),
    bestHistory: numbers(j.bestHistory, 'bestHistory'),
    evaluations: count(j.evaluations, 'evaluations'),
  };
}
