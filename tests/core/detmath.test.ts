import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import * as dm from '../../src/core/detmath.ts';

/** Distance in units in the last place between two doubles of the same sign. */
function ulps(a: number, b: number): number {
  if (Object.is(a, b)) return 0;
  const bits = new BigInt64Array(new Float64Array([a, b]).buffer);
  const d = bits[0] - bits[1];
  return Number(d < 0n ? -d : d);
}

const bitsOf = (x: number) => new BigUint64Array(new Float64Array([x]).buffer)[0].toString(16);

describe('engine-independent elementary functions', () => {
  const finite = (min: number, max: number) => fc.double({ min, max, noNaN: true, noDefaultInfinity: true });
  const cases: [string, (x: number) => number, (x: number) => number, fc.Arbitrary<number>, number][] = [
    ['exp', dm.exp, Math.exp, finite(-745, 709), 1],
    ['log', dm.log, Math.log, finite(1e-300, 1e300), 1],
    ['log1p', dm.log1p, Math.log1p, finite(0, 1e12), 2],
    ['sin', dm.sin, Math.sin, finite(-1e4, 1e4), 2],
    ['cos', dm.cos, Math.cos, finite(-1e4, 1e4), 2],
    ['atan', dm.atan, Math.atan, finite(-1e10, 1e10), 1],
  ];
  for (const [name, ours, theirs, domain, tolerance] of cases) {
    it(`${name} is within ${tolerance} ulp of Math.${name}`, () => {
      fc.assert(fc.property(domain, (x) => ulps(ours(x), theirs(x)) <= tolerance), { numRuns: 20_000 });
    });
  }

  it('tanh and the sigmoid are close to Math.tanh and 1/(1+e^−x) in absolute terms', () => {
    fc.assert(
      fc.property(finite(-40, 40), (x) => Math.abs(dm.tanh(x) - Math.tanh(x)) < 1e-15 && Math.abs(dm.sigmoid(x) - 1 / (1 + Math.exp(-x))) < 1e-15),
      { numRuns: 20_000 },
    );
  });

  it('atan2 is within 2 ulp of Math.atan2 in every quadrant, with its special cases', () => {
    fc.assert(fc.property(finite(-1e6, 1e6), finite(-1e6, 1e6), (y, x) => ulps(dm.atan2(y, x), Math.atan2(y, x)) <= 2), { numRuns: 20_000 });
    for (const [y, x] of [[0, 1], [-0, 1], [0, -1], [-0, -1], [0, 0], [0, -0], [1, 0], [-1, 0], [Infinity, 1], [1, -Infinity], [-Infinity, -Infinity]]) {
      expect(dm.atan2(y, x), `atan2(${y}, ${x})`).toBe(Math.atan2(y, x));
    }
  });

  it('handles the edges as Math does', () => {
    expect(dm.exp(1000)).toBe(Infinity);
    expect(dm.exp(-1000)).toBe(0);
    expect(dm.exp(-740)).toBeGreaterThan(0); // subnormal
    expect(dm.log(0)).toBe(-Infinity);
    expect(dm.log(-1)).toBeNaN();
    expect(dm.log(5e-324)).toBeCloseTo(Math.log(5e-324), 10);
    expect(dm.log1p(0)).toBe(0);
    expect(dm.tanh(50)).toBe(1);
    expect(dm.tanh(-50)).toBe(-1);
    expect(dm.sin(Infinity)).toBeNaN();
  });

  // These bits are the contract: the same in Node, in every browser, on every machine. A change
  // here changes every evolved genome's replay (tests/e2e/demo.spec.ts checks a browser against them end to end).
  it('gives these exact bits', () => {
    expect([dm.exp(1), dm.exp(-3.7), dm.log(10), dm.log1p(1e-3), dm.tanh(0.3), dm.sigmoid(-2.5), dm.sin(2), dm.cos(7), dm.atan2(-1, -3)].map(bitsOf)).toEqual([
      '4005bf0a8b14576a', '3f99511fc6871044', '40026bb1bbb55516', '3f5060354f8c3ebf', '3fd2a4dda7d914f9', '3fb36b7112534847', '3fed18f6ead1b446', '3fe81ff79ed92017', 'c0068f095fdf593c',
    ]);
    // Either side of the common-range paths' bounds (exp: −708, 709; log: the smallest normal).
    expect([-745, -740, -708.0000000000001, -708, -707.9999999999999, 708.9999999999999, 709, 709.5].map((x) => bitsOf(dm.exp(x)))).toEqual([
      '1', '55', '17c8ab2288c6b2', '17c8ab2288c9ab', '17c8ab2288cca4', '7fdd422d2be5d8f2', '7fdd422d2be5dc9b', '7fe81e9b4b52d0c9',
    ]);
    expect([5e-324, 1e-310, 2.225073858507201e-308, 2.2250738585072014e-308, 2.225073858507202e-308, 1.7976931348623157e308].map((x) => bitsOf(dm.log(x)))).toEqual([
      'c0874385446d71c3', 'c0864e69394d9508', 'c086232bdd7abcd2', 'c086232bdd7abcd2', 'c086232bdd7abcd2', '40862e42fefa39ef',
    ]);
    const digest = (f: (x: number) => number, scale: number) => {
      let h = 0n;
      for (let i = 1; i <= 10000; i++) {
        const x = (((i * 0.6180339887498949) % 1) - 0.5) * scale;
        h = (h * 31n + new BigUint64Array(new Float64Array([f(x)]).buffer)[0]) & 0xffffffffffffffffn;
      }
      return h.toString(16);
    };
    expect({
      exp: digest(dm.exp, 80),
      log: digest((x) => dm.log(Math.abs(x) + 1e-9), 1e6),
      log1p: digest((x) => dm.log1p(Math.abs(x)), 100),
      tanh: digest(dm.tanh, 10),
      sigmoid: digest(dm.sigmoid, 40),
      sin: digest(dm.sin, 200),
      cos: digest(dm.cos, 200),
      atan2: digest((x) => dm.atan2(x, 0.37 - x * x), 20),
    }).toEqual({ exp: '1cd9052eb859ea62', log: '29ddf793a6c3eee1', log1p: '5f1028e197420e7e', tanh: 'd195410c4d4eed7b', sigmoid: 'ee53385351a27b15', sin: '461c385891757a21', cos: '28b5aac6e1ad587b', atan2: '94277a8c3167ab92' });
  });
});
