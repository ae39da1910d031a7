import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import * as dm from '../../src/core/detmath.ts';
import { randomPopulation } from '../../src/core/es/index.ts';
import { centerCrossingGenome } from '../../src/core/init.ts';
import { createRng } from '../../src/core/random.ts';
import { Network, centerCrossingBiases, freeRunTrace, geneBounds, geneLayout, measureOscillation, parameterCount, type NetworkShape } from '../../src/core/network.ts';


describe('network layout', () => {
  it('counts parameters per variant', () => {
    expect(parameterCount({ inputs: 10, outputs: 3, neurons: 3 })).toBe(9 + 3 + 3 + 30 + 9 + 3);
    expect(parameterCount({ inputs: 10, outputs: 3, neurons: 0 })).toBe(30 + 3);
    const layout = geneLayout({ inputs: 2, outputs: 1, neurons: 2 });
    expect(layout.weights).toEqual({ offset: 0, length: 4 });
    expect(layout.outputBiases).toEqual({ offset: layout.size - 1, length: 1 });
  });

  it('center-crossing biases are minus half the incoming weights', () => {
    const w = [4, -2, 6, 1];
    expect(Array.from(centerCrossingBiases(w, 2))).toEqual([-1, -3.5]);
  });
});

describe('Network.step', () => {
  it('gives exact outputs for fixed weights', () => {
    const shape: NetworkShape = { inputs: 1, outputs: 1, neurons: 2 };
    // W, θ, ln τ, U, V, b
    const genome = [1, -1, 2, 0, /* θ */ 0.5, -0.5, /* ln τ */ 0, Math.log(0.5), /* U */ 1, 2, /* V */ 1, -1, /* b */ 0.25];
    const net = new Network(shape, genome);
    const sig = (x: number) => 1 / (1 + dm.exp(-x)); // the engine-independent functions the network uses
    // By hand: y0 = (0.1, 0.2), one Euler step of dt = 0.01 with input 0.5.
    const s0 = [sig(0.1 + 0.5), sig(0.2 - 0.5)];
    const y1 = [0.1 + 0.01 * (-0.1 + 1 * s0[0] - 1 * s0[1] + 1 * 0.5), 0.2 + (0.01 / 0.5) * (-0.2 + 2 * s0[0] + 0 * s0[1] + 2 * 0.5)];
    const s1 = [sig(y1[0] + 0.5), sig(y1[1] - 0.5)];
    const out = net.step([0.5], 0.01);
    expect(out[0]).toBe(dm.tanh(1 * s1[0] - 1 * s1[1] + 0.25));
    expect(Array.from(net.neuronOutputs)).toEqual(s1);
  });

  it('with no CPG the inputs drive the outputs directly (reflexes)', () => {
    const net = new Network({ inputs: 2, outputs: 1, neurons: 0 }, [0.5, -1, 0.1]);
    expect(net.step([1, 2], 0.01)[0]).toBe(dm.tanh(0.5 - 2 + 0.1));
  });

  it('with reflexes beside the CPG: zero reflex genes change nothing, others act on the outputs within a step', () => {
    const shape: NetworkShape = { inputs: 3, outputs: 2, neurons: 3 };
    const withReflexes: NetworkShape = { ...shape, reflexes: true };
    const layout = geneLayout(withReflexes);
    expect(layout.reflexWeights).toEqual({ offset: parameterCount(shape), length: 6 });
    expect(layout.size).toBe(parameterCount(shape) + 6);
    const base = centerCrossingGenome(shape, createRng(3), { targetPeriod: 0.8 });
    const padded = new Float32Array(layout.size);
    padded.set(base);
    const a = new Network(shape, base);
    const b = new Network(withReflexes, padded);
    const inputs = [0.3, -0.7, 1.1];
    for (let t = 0; t < 50; t++) expect(Array.from(b.step(inputs, 0.01))).toEqual(Array.from(a.step(inputs, 0.01)));
    // R[1][2] = 2: output 1 gains 2 × input 2 before the tanh, at once.
    padded[layout.reflexWeights.offset + 1 * 3 + 2] = 2;
    const c = new Network(withReflexes, padded);
    const fresh = new Network(shape, base);
    const out = c.step(inputs, 0.01);
    const ref = fresh.step(inputs, 0.01);
    expect(out[0]).toBe(ref[0]);
    expect(out[1]).toBeCloseTo(Math.tanh(Math.atanh(ref[1]) + 2 * 1.1), 12);
    // No CPG: reflexes are the whole controller already; the flag adds no genes.
    expect(parameterCount({ inputs: 3, outputs: 2, neurons: 0, reflexes: true })).toBe(parameterCount({ inputs: 3, outputs: 2, neurons: 0 }));
  });

  it('with the reflex gate: a second reflex matrix acts on the outputs whose leg is in the air, the first on those in stance', () => {
    const reflexes: NetworkShape = { inputs: 3, outputs: 2, neurons: 3, reflexes: true };
    const gated: NetworkShape = { ...reflexes, reflexGate: true };
    const layout = geneLayout(gated);
    expect(layout.reflexWeights).toEqual(geneLayout(reflexes).reflexWeights);
    expect(layout.swingReflexWeights).toEqual({ offset: parameterCount(reflexes), length: 6 });
    expect(layout.size).toBe(parameterCount(reflexes) + 6);
    // The gate needs reflexes, and they a CPG: without them it adds no genes.
    expect(parameterCount({ inputs: 3, outputs: 2, neurons: 3, reflexGate: true })).toBe(parameterCount({ inputs: 3, outputs: 2, neurons: 3 }));
    expect(parameterCount({ inputs: 3, outputs: 2, neurons: 0, reflexes: true, reflexGate: true })).toBe(parameterCount({ inputs: 3, outputs: 2, neurons: 0 }));
    const { lower, upper } = geneBounds(gated);
    expect(lower[layout.swingReflexWeights.offset]).toBe(-8);
    expect(upper[layout.size - 1]).toBe(8);

    const base = centerCrossingGenome(reflexes, createRng(4), { targetPeriod: 0.8 });
    base[layout.reflexWeights.offset + 2] = 1.5; // R[0][2]
    const genes = new Float32Array(layout.size);
    genes.set(base);
    genes[layout.swingReflexWeights.offset + 3 + 1] = -3; // S[1][1]
    const inputs = [0.3, -0.7, 1.1];
    // In stance (the start) the gated network is the ungated one, bit for bit.
    const plain = new Network(reflexes, base);
    const net = new Network(gated, genes);
    expect(Array.from(net.stance)).toEqual([1, 1]);
    for (let t = 0; t < 20; t++) expect(Array.from(net.step(inputs, 0.01))).toEqual(Array.from(plain.step(inputs, 0.01)));
    // Output 1's leg lifts: its stance reflexes (none) give way to S[1][1]; output 0 is unchanged.
    const lifted = new Network(gated, genes);
    const unchanged = new Network(reflexes, base);
    for (let t = 0; t < 20; t++) {
      unchanged.step(inputs, 0.01);
      lifted.step(inputs, 0.01);
    }
    lifted.stance[1] = 0;
    const out = lifted.step(inputs, 0.01);
    const ref = unchanged.step(inputs, 0.01);
    expect(out[0]).toBe(ref[0]);
    expect(out[1]).toBeCloseTo(Math.tanh(Math.atanh(ref[1]) - 3 * -0.7), 12);
    lifted.reset();
    expect(Array.from(lifted.stance)).toEqual([1, 1]);
  });

  it('equals the equations, step by step in their order, bit for bit, for every size (3 has its own kernel)', () => {
    /** The CTRNN of network.ts's header as plain loops: the reference the kernels must match. */
    function referenceRun(shape: NetworkShape, genome: ArrayLike<number>, inputs: number[][], stances: number[][], dt: number): number[][] {
      const { inputs: nIn, outputs: nOut, neurons: n } = shape;
      const L = geneLayout(shape);
      const g = (r: { offset: number }, i: number) => genome[r.offset + i];
      const y = Array.from({ length: n }, (_, i) => 0.1 * (i + 1));
      let s = y.map((yi, i) => dm.sigmoid(yi + g(L.biases, i)));
      return inputs.map((x, t) => {
        const drive = y.map((yi, i) => {
          let a = -yi;
          for (let j = 0; j < n; j++) a += g(L.weights, i * n + j) * s[j];
          for (let k = 0; k < nIn; k++) a += g(L.inputWeights, i * nIn + k) * x[k];
          return a;
        });
        for (let i = 0; i < n; i++) y[i] += dt * (1 / dm.exp(g(L.logTau, i))) * drive[i];
        s = y.map((yi, i) => dm.sigmoid(yi + g(L.biases, i)));
        return Array.from({ length: nOut }, (_, m) => {
          let a = g(L.outputBiases, m);
          for (let i = 0; i < n; i++) a += g(L.outputWeights, m * n + i) * s[i];
          const reflexes = L.swingReflexWeights.length > 0 && stances[t][m] === 0 ? L.swingReflexWeights : L.reflexWeights;
          for (let k = 0; k < reflexes.length / nOut; k++) a += g(reflexes, m * nIn + k) * x[k];
          return dm.tanh(a);
        });
      });
    }
    fc.assert(
      fc.property(fc.constantFrom(2, 3, 4), fc.boolean(), fc.boolean(), fc.integer({ min: 1, max: 12 }), fc.integer({ min: 0, max: 2 ** 31 - 1 }), (neurons, reflexes, reflexGate, nIn, seed) => {
        const shape: NetworkShape = { inputs: nIn, outputs: 1 + (seed % 8), neurons: neurons as 2 | 3 | 4, reflexes, reflexGate };
        const rng = createRng(seed);
        const { lower, upper } = geneBounds(shape);
        // Center-crossing CPGs oscillate unsaturated, where a change of rounding shows at once.
        const genome = seed % 3 > 0 ? centerCrossingGenome(shape, rng, { targetPeriod: 0.5 }) : randomPopulation(1, parameterCount(shape), lower, upper, rng)[0];
        const inputs = Array.from({ length: 20 }, () => Array.from({ length: nIn }, () => rng.uniform(-2, 2)));
        const stances = inputs.map(() => Array.from({ length: shape.outputs }, () => (rng.next() < 0.5 ? 1 : 0)));
        const net = new Network(shape, genome);
        const got = inputs.map((x, t) => {
          net.stance.set(stances[t]);
          return Array.from(net.step(x, 0.01));
        });
        expect(got).toEqual(referenceRun(shape, genome, inputs, stances, 0.01));
      }),
      { numRuns: 80 },
    );
  });

  it('refuses a genome of the wrong length', () => {
    expect(() => new Network({ inputs: 2, outputs: 1, neurons: 0 }, [1])).toThrow(/needs 3/);
  });
});

describe('center-crossing initialisation', () => {
  for (const neurons of [2, 3, 4] as const) {
    it(`gives ${neurons}-neuron CPGs that oscillate at the target period`, () => {
      const shape: NetworkShape = { inputs: 14, outputs: 6, neurons };
      const rng = createRng(neurons);
      for (let i = 0; i < 5; i++) {
        const g = centerCrossingGenome(shape, rng, { targetPeriod: 0.8 });
        const layout = geneLayout(shape);
        const w = g.subarray(layout.weights.offset, layout.weights.offset + neurons * neurons);
        const theta = centerCrossingBiases(w, neurons);
        for (let k = 0; k < neurons; k++) expect(g[layout.biases.offset + k]).toBe(Math.fround(theta[k]));
        const osc = measureOscillation(shape, g);
        expect(osc.oscillates).toBe(true);
        expect(osc.amplitude).toBeGreaterThan(0.1);
        expect(Math.abs(osc.period - 0.8)).toBeLessThan(0.08);
      }
    });
  }

  it('random initialisation stays within the gene bounds and mostly does not oscillate', () => {
    const shape: NetworkShape = { inputs: 14, outputs: 6, neurons: 3 };
    const { lower, upper } = geneBounds(shape);
    let oscillating = 0;
    for (const g of randomPopulation(20, lower.length, lower, upper, createRng(7))) {
      g.forEach((x, k) => {
        expect(x).toBeGreaterThanOrEqual(lower[k]);
        expect(x).toBeLessThanOrEqual(upper[k]);
      });
      if (measureOscillation(shape, g).oscillates) oscillating++;
    }
    expect(oscillating).toBeLessThan(10);
  });

  it('a CPG with no coupling does not oscillate', () => {
    const shape: NetworkShape = { inputs: 1, outputs: 1, neurons: 2 };
    const g = new Float32Array(geneLayout(shape).size);
    expect(measureOscillation(shape, g).oscillates).toBe(false);
  });
});

describe('freeRunTrace', () => {
  it('follows Network.step under zero inputs bit for bit', () => {
    fc.assert(
      fc.property(fc.constantFrom(2, 3, 4), fc.integer({ min: 0, max: 2 ** 31 - 1 }), (neurons, seed) => {
        const shape: NetworkShape = { inputs: 5, outputs: 2, neurons: neurons as 2 | 3 | 4 };
        const rng = createRng(seed);
        const g = seed % 2 === 0 ? centerCrossingGenome(shape, rng, { targetPeriod: 0.5 }) : randomPopulation(1, parameterCount(shape), geneBounds(shape).lower, geneBounds(shape).upper, rng)[0];
        const net = new Network(shape, g);
        const zero = new Float64Array(shape.inputs);
        const steps = 300;
        const expected = new Float64Array(100);
        for (let t = 0; t < steps; t++) {
          net.step(zero, 0.01);
          if (t >= steps - 100) expected[t - (steps - 100)] = net.neuronOutputs[0];
        }
        expect(Array.from(freeRunTrace(shape, g, 0.01, steps, 100))).toEqual(Array.from(expected));
      }),
      { numRuns: 60 },
    );
  });
});
