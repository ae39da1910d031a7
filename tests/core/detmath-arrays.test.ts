import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import * as dm from '../../src/core/detmath.ts';

/**
 * The array forms are what the controller's kernels call; the scalar forms are the contract
 * (tests/core/detmath.test.ts pins their bits). The two must agree bit for bit everywhere,
 * edges included, or a gait would replay differently in the free run and in the episode.
 */
describe('the array forms of exp, the sigmoid and tanh', () => {
  const edges = [0, -0, 1e-300, -1e-300, 5e-324, 3.725290298461914e-9, -3.725290298461914e-9, 1e-8, -1e-8, 0.5, -0.5, 22, -22, 22.000001, 100, -100, 354, 355, 708, -708, 709, -709, 709.8, -745.2, -746, 1000, -1000, Infinity, -Infinity, NaN];
  const doubles = fc.oneof(fc.double(), fc.double({ min: -30, max: 30 }), fc.constantFrom(...edges));
  const forms: [string, (x: number) => number, (x: Float64Array, out: Float64Array, n: number) => void][] = [
    ['exp', dm.exp, dm.expArray],
    ['sigmoid', dm.sigmoid, dm.sigmoidArray],
    ['tanh', dm.tanh, dm.tanhArray],
  ];
  for (const [name, scalar, array] of forms) {
    it(`${name}Array gives ${name}'s bits, into another array and in place`, () => {
      fc.assert(
        fc.property(fc.array(doubles, { maxLength: 40 }), (xs) => {
          const x = Float64Array.from(xs);
          const out = new Float64Array(x.length);
          array(x, out, x.length);
          const inPlace = Float64Array.from(xs);
          array(inPlace, inPlace, inPlace.length);
          return xs.every((v, i) => Object.is(out[i], scalar(v)) && Object.is(inPlace[i], scalar(v)) && Object.is(x[i], v));
        }),
        { numRuns: 5_000 },
      );
    });

    it(`${name}Array leaves the elements from n on as they were`, () => {
      const x = Float64Array.from([0.3, -1.2, 4, 7]);
      const out = Float64Array.from([9, 9, 9, 9]);
      array(x, out, 2);
      expect(Array.from(out)).toEqual([scalar(0.3), scalar(-1.2), 9, 9]);
    });
  }
});
