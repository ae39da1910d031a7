import { describe, expect, it } from 'vitest';
import { createRng } from '../../../src/core/random.ts';
import { ES_DEFAULTS, defaultPopulationSize, esStateFromJSON, initState, makeEsConfig, validateEsConfig } from '../../../src/core/es/index.ts';

describe('EsConfig', () => {
  it('fills the Table 1 defaults', () => {
    const c = makeEsConfig({ numDims: 62 });
    expect(c).toMatchObject({ ...ES_DEFAULTS, populationSize: 100, numDims: 62 });
    expect(validateEsConfig(c)).toEqual([]);
  });

  it('sizes the population like the paper: 62, 93 → 100 and 206 → 250', () => {
    expect([62, 93, 206].map(defaultPopulationSize)).toEqual([100, 100, 250]);
  });

  it('names the field and its allowed range', () => {
    expect(() => makeEsConfig({ numDims: 0 })).toThrow(/numDims must be an integer ≥ 1, got 0/);
    expect(() => makeEsConfig({ numDims: 4, mutationProbability: 1.5 })).toThrow(/mutationProbability must be in \(0, 1\]/);
    expect(() => makeEsConfig({ numDims: 4, adaptFactor: 1 })).toThrow(/adaptFactor must be in \(0, 1\)/);
    expect(() => makeEsConfig({ numDims: 4, stepSizeBounds: [0.5, 0.1] })).toThrow(/stepSizeBounds/);
    expect(() => makeEsConfig({ numDims: 4, initialStepSize: 2 })).toThrow(/within stepSizeBounds/);
    expect(() => makeEsConfig({ numDims: 4, geneScales: [1, 1] })).toThrow(/geneScales must have numDims = 4/);
    expect(() => makeEsConfig({ numDims: 2, geneBounds: { lower: 1, upper: [2, 0] } })).toThrow(/gene 1/);
    // 'paper' ignores the bounds, so σ0 outside them is fine there.
    expect(makeEsConfig({ numDims: 4, initialStepSize: 2, stepSizeRule: 'paper' }).initialStepSize).toBe(2);
  });

  it('rejects mismatched populations and malformed saved states', () => {
    const config = makeEsConfig({ numDims: 2, populationSize: 3 });
    const pop = [new Float32Array(2), new Float32Array(2)];
    expect(() => initState(config, pop, [0, 0], createRng(1))).toThrow(/populationSize = 3/);
    expect(() => esStateFromJSON({ population: [[1]], fitness: [0], rng: [0, 0, 0, 0] })).toThrow(/all zero/);
    expect(() => esStateFromJSON(null)).toThrow(/object/);
  });
});
