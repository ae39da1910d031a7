import { describe, expect, it } from 'vitest';
import { createRng } from '../../../src/core/random.ts';
import {
  ask,
  esStateFromJSON,
  esStateToJSON,
  initState,
  makeEsConfig,
  paperEs,
  populationAround,
  randomPopulation,
  rescoreParents,
  stop,
  tell,
  type EsState,
} from '../../../src/core/es/index.ts';
import { constant, evolve, sphere, startAt } from './helpers.ts';

/** A run from a fixed seed: 5-D sphere, μ = 10, uniform start in [-1, 1]. */
function pinnedRun(generations: number): EsState {
  const config = makeEsConfig({ numDims: 5, populationSize: 10 });
  const rng = createRng(7);
  const population = randomPopulation(10, 5, -1, 1, rng);
  const state = initState(config, population, population.map(sphere), rng.fork('es'));
  return evolve(config, state, sphere, generations);
}

/** State after init with all parents at fitness 0; children get `childFitness` in order. */
function oneGeneration(childFitness: number[], options: Parameters<typeof makeEsConfig>[0]) {
  const config = makeEsConfig(options);
  const asked = ask(config, startAt(config, 0, constant));
  return tell(config, asked.state, asked.offspring, asked.parentIndex, childFitness);
}

describe('paper ES', () => {
  it('gives pinned numbers after 3 generations on the 5-D sphere (seed 7)', () => {
    const state = pinnedRun(3);
    expect(state.generation).toBe(3);
    expect(state.evaluations).toBe(40);
    // σ0 = 0.1; success rates 0.4, 0.2, 0.5 → σ/c, unchanged, σ/c.
    expect(state.stepSize).toBe(0.1 / 0.85 / 0.85);
    expect(state.bestFitness).toBe(-0.1402709573492223);
    expect(Array.from(state.bestGenome!.subarray(0, 3))).toEqual([
      0.006305371876806021, -0.0011778792832046747, 0.05147166922688484,
    ]);
    expect(state.rng).toEqual([569005263, 1908920336, 1590516997, 2903516869]);
  });

  it('is deterministic: the same seed gives the identical state', () => {
    expect(esStateToJSON(pinnedRun(20))).toEqual(esStateToJSON(pinnedRun(20)));
  });

  it('resumes exactly from a state saved as JSON', () => {
    const config = makeEsConfig({ numDims: 5, populationSize: 10 });
    const start = startAt(config, 1, sphere, 3);
    const straight = evolve(config, start, sphere, 30);
    const half = evolve(config, start, sphere, 15);
    const restored = esStateFromJSON(JSON.parse(JSON.stringify(esStateToJSON(half))));
    expect(esStateToJSON(evolve(config, restored, sphere, 15))).toEqual(esStateToJSON(straight));
  });

  it('raises σ above 1/5 success, lowers it below, keeps it at exactly 1/5', () => {
    const base = { numDims: 4, populationSize: 10, initialStepSize: 0.1 };
    const children = (wins: number) => Array.from({ length: 10 }, (_, i) => (i < wins ? 1 : -1));
    const up = oneGeneration(children(3), base);
    expect(up.metrics.successRate).toBeCloseTo(0.3);
    expect(up.state.stepSize).toBe(0.1 / 0.85);
    const down = oneGeneration(children(1), base);
    expect(down.state.stepSize).toBe(0.1 * 0.85);
    expect(oneGeneration(children(2), base).state.stepSize).toBe(0.1);
    // Equal to the parent is no success.
    expect(oneGeneration(new Array(10).fill(0), base).metrics.successRate).toBe(0);
  });

  it('keeps σ within bounds in bounded mode and lets it collapse in paper mode on a plateau', () => {
    const bounded = makeEsConfig({ numDims: 5, populationSize: 10 });
    const sigmas: number[] = [];
    let restarts = 0;
    evolve(bounded, startAt(bounded, 0.5, constant), constant, 150, (s, m) => {
      sigmas.push(s.stepSize);
      if (m.restarted) restarts++;
    });
    expect(Math.min(...sigmas)).toBe(0.05);
    expect(Math.max(...sigmas)).toBeLessThanOrEqual(1);
    expect(restarts).toBe(6); // every restartAfter = 25 generations without a new best
    expect(sigmas[24]).toBe(0.1);

    const paper = makeEsConfig({ numDims: 5, populationSize: 10, stepSizeRule: 'paper', restartAfter: 0 });
    const end = evolve(paper, startAt(paper, 0.5, constant), constant, 150);
    expect(end.stepSize).toBeLessThan(1e-10);
    expect(end.stepSize).toBeGreaterThanOrEqual(1e-12);
    expect(stop(paper, end).map((r) => r.reason)).toContain('stepSize');
  });

  it('never loses the best under noisy fitness (elitism)', () => {
    const config = makeEsConfig({ numDims: 6, populationSize: 12 });
    const noise = createRng(99);
    const noisy = (g: Float32Array) => sphere(g) + 0.5 * noise.normal();
    let previous = -Infinity;
    let violations = 0;
    evolve(config, startAt(config, 1, noisy), noisy, 200, (s) => {
      if (s.bestFitness < previous) violations++;
      if (s.fitness[0] !== s.bestFitness || !s.population.includes(s.bestGenome!)) violations++;
      for (let i = 1; i < s.fitness.length; i++) if (s.fitness[i] > s.fitness[i - 1]) violations++;
      previous = s.bestFitness;
    });
    expect(violations).toBe(0);
  });

  it('ranks NaN and infinite fitness last and never makes them best', () => {
    const config = makeEsConfig({ numDims: 3, populationSize: 4 });
    const asked = ask(config, startAt(config, 0, constant));
    const { state, metrics } = tell(config, asked.state, asked.offspring, asked.parentIndex, [NaN, Infinity, 1, -Infinity]);
    expect(state.bestFitness).toBe(1);
    expect(state.bestGenome).toBe(state.population[0]);
    expect(Array.from(state.fitness)).toEqual([1, 0, 0, 0]);
    expect(metrics.successRate).toBe(0.25);
    expect(metrics.mean).toBe(0.25);

    // A population that failed entirely has no best until a finite fitness arrives.
    const failed = initState(config, asked.offspring, [NaN, NaN, NaN, NaN], createRng(1));
    expect(failed.bestGenome).toBeNull();
    expect(failed.bestFitness).toBe(-Infinity);
    const next = ask(config, failed);
    const told = tell(config, next.state, next.offspring, next.parentIndex, [NaN, -3, NaN, NaN]);
    expect(told.state.bestFitness).toBe(-3);
    expect(told.metrics.successRate).toBe(0.25);
    expect(Number.isNaN(tell(config, next.state, next.offspring, next.parentIndex, [NaN, NaN, NaN, NaN]).metrics.mean)).toBe(true);
  });

  it('keeps genes float32-exact and within gene bounds; scale 0 freezes a gene', () => {
    const config = makeEsConfig({
      numDims: 4,
      populationSize: 10,
      initialStepSize: 1,
      geneBounds: { lower: [-0.3, -0.3, -0.3, -0.3], upper: 0.3 },
      geneScales: [0, 1, 1, 1],
    });
    const start = populationAround([0.1, 0, 0, 0], 10, 0, createRng(4));
    let state = initState(config, start, start.map(sphere), createRng(5));
    let bad = 0;
    for (let g = 0; g < 30; g++) {
      const asked = ask(config, state);
      for (const child of asked.offspring) {
        if (child[0] !== Math.fround(0.1)) bad++;
        for (const x of child) if (Math.fround(x) !== x || x < Math.fround(-0.3) || x > Math.fround(0.3)) bad++;
      }
      state = tell(config, asked.state, asked.offspring, asked.parentIndex, asked.offspring.map(sphere)).state;
    }
    expect(bad).toBe(0);
  });

  it('asks exactly μ children, mutated, two per tournament winner', () => {
    const config = makeEsConfig({ numDims: 5, populationSize: 7 });
    const state = startAt(config, 1, sphere);
    const asked = ask(config, state);
    expect(asked.offspring).toHaveLength(7);
    expect(asked.parentIndex).toHaveLength(7);
    for (let i = 0; i + 1 < 7; i += 2) expect(asked.parentIndex[i]).toBe(asked.parentIndex[i + 1]);
    for (const child of asked.offspring) expect(Array.from(child).some((x) => x !== 1)).toBe(true);
    expect(asked.state.rng).not.toEqual(state.rng);
    // ask is pure: the same state gives the same children.
    expect(ask(config, state).offspring).toEqual(asked.offspring);
  });

  it('optimises the 10-D sphere by orders of magnitude within 100 generations', () => {
    for (const stepSizeRule of ['bounded', 'paper'] as const) {
      const config = makeEsConfig({ numDims: 10, populationSize: 20, stepSizeRule });
      const start = startAt(config, 1, sphere);
      expect(start.bestFitness).toBeCloseTo(-10);
      const end = evolve(config, start, sphere, 100);
      expect(end.bestFitness).toBeGreaterThan(-1e-2);
    }
  });

  it('reports stop reasons: stalled on constant fitness, maxGenerations at the cap', () => {
    const config = makeEsConfig({ numDims: 3, populationSize: 6, stallWindow: 10, maxGenerations: 25 });
    const reasonsAt: string[][] = [];
    evolve(config, startAt(config, 0, constant), constant, 25, (s) => reasonsAt.push(stop(config, s).map((r) => r.reason)));
    // 2 windows of history (init included) first exist after generation 19.
    expect(reasonsAt[17]).toEqual([]);
    expect(reasonsAt[18]).toEqual(['stalled']);
    expect(reasonsAt[23]).toEqual(['stalled']);
    expect(reasonsAt[24]).toEqual(['maxGenerations', 'stalled']);
    const messages = stop(config, evolve(config, startAt(config, 0, constant), constant, 25)).map((r) => r.message);
    expect(messages[0]).toMatch(/maxGenerations = 25/);

    // A run that is still improving is not stalled.
    const sphereConfig = makeEsConfig({ numDims: 10, populationSize: 20, stallWindow: 10 });
    const running = evolve(sphereConfig, startAt(sphereConfig, 1, sphere), sphere, 40);
    expect(stop(sphereConfig, running)).toEqual([]);
  });

  it('rescores parents: re-ranked, the best and the stall history restart from them', () => {
    const config = makeEsConfig({ numDims: 3, populationSize: 6, stallWindow: 10, maxGenerations: 100 });
    const stalled = evolve(config, startAt(config, 0, constant), constant, 30);
    expect(stop(config, stalled).map((r) => r.reason)).toEqual(['stalled']);
    const rescored = rescoreParents(stalled, [1, 5, 2, 5, 3, 0]);
    expect(Array.from(rescored.fitness)).toEqual([5, 5, 3, 2, 1, 0]);
    expect(rescored.population[0]).toBe(stalled.population[1]);
    expect(rescored.bestFitness).toBe(5);
    expect(rescored.bestHistory).toEqual([5]);
    expect(rescored.evaluations).toBe(stalled.evaluations + 6);
    // Not stalled again until two windows under the new test have passed.
    expect(stop(config, rescored)).toEqual([]);
    expect(() => rescoreParents(stalled, [1, 2])).toThrow(/need 6 fitness values/);
  });

  it('offers the same operations through the Strategy interface', () => {
    const config = makeEsConfig({ numDims: 5, populationSize: 10 });
    const population = Array.from({ length: 10 }, () => new Float32Array(5).fill(1));
    let state = paperEs.init(config, population, population.map(sphere), createRng(1));
    for (let g = 0; g < 3; g++) {
      const asked = paperEs.ask(config, state);
      state = paperEs.tell(config, asked.state, asked, asked.offspring.map(sphere)).state;
    }
    expect(esStateToJSON(state)).toEqual(esStateToJSON(evolve(config, startAt(config, 1, sphere), sphere, 3)));
    expect(paperEs.stop(config, state)).toEqual([]);
  });
});
