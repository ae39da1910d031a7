import { describe, expect, it } from 'vitest';
import { createRng, deriveSeed, restoreRng } from '../../src/core/random.ts';

describe('random', () => {
  it('matches the xoshiro128** reference output for state [1, 2, 3, 4]', () => {
    // From the authors' C code (prng.di.unimi.it/xoshiro128starstar.c), compiled and run.
    const rng = restoreRng([1, 2, 3, 4]);
    expect(Array.from({ length: 6 }, () => rng.nextUint32())).toEqual([11520, 0, 5927040, 70819200, 2031721883, 1637235492]);
  });

  it('gives pinned first values for seed 42', () => {
    const rng = createRng(42);
    expect(rng.getState()).toEqual([551831576, 144025891, 322543647, 3034809370]);
    expect(Array.from({ length: 4 }, () => rng.nextUint32())).toEqual([660444221, 3652823732, 77672526, 910233633]);
    expect(rng.next()).toBe(PINNED.next);
    expect(rng.normal()).toBe(PINNED.normal);
    expect(rng.int(10)).toBe(PINNED.int);
  });

  it('continues the same sequence after a state round trip through JSON', () => {
    const rng = createRng(123);
    for (let i = 0; i < 37; i++) rng.normal();
    const saved = JSON.parse(JSON.stringify(rng.getState())) as number[];
    const draw = (r: ReturnType<typeof createRng>) => [r.next(), r.normal(), r.int(1000), r.nextUint32(), r.uniform(-2, 3)];
    const expected = [draw(rng), draw(rng)];
    const restored = restoreRng(saved);
    expect([draw(restored), draw(restored)]).toEqual(expected);
  });

  it('next() is in [0, 1) and seeds modulo 2^32 are equal', () => {
    const rng = createRng(5);
    let outside = 0;
    for (let i = 0; i < 10000; i++) {
      const x = rng.next();
      if (!(x >= 0 && x < 1)) outside++;
    }
    expect(outside).toBe(0);
    expect(createRng(-1).getState()).toEqual(createRng(2 ** 32 - 1).getState());
    expect(() => createRng(1.5)).toThrow(/integer/);
  });

  it('int(n) covers 0..n-1 evenly and rejects bad n', () => {
    const rng = createRng(9);
    const counts = new Array<number>(7).fill(0);
    let outside = 0;
    for (let i = 0; i < 70000; i++) {
      const k = rng.int(7);
      if (Number.isInteger(k) && k >= 0 && k < 7) counts[k]++;
      else outside++;
    }
    expect(outside).toBe(0);
    for (const c of counts) expect(Math.abs(c - 10000)).toBeLessThan(500);
    expect(rng.int(1)).toBe(0);
    const big = rng.int(2 ** 32);
    expect(big >= 0 && big < 2 ** 32).toBe(true);
    expect(() => rng.int(0)).toThrow(/1\.\.2\^32/);
    expect(() => rng.int(2.5)).toThrow();
  });

  it('normal() has mean 0 and variance 1 over 1e5 draws', () => {
    const rng = createRng(2024);
    const n = 100000;
    let sum = 0;
    let sumSq = 0;
    for (let i = 0; i < n; i++) {
      const x = rng.normal();
      sum += x;
      sumSq += x * x;
    }
    const mean = sum / n;
    const variance = sumSq / n - mean * mean;
    expect(Math.abs(mean)).toBeLessThan(0.015);
    expect(Math.abs(variance - 1)).toBeLessThan(0.02);
  });

  it('fork() derives independent generators without advancing the parent', () => {
    const rng = createRng(77);
    const before = rng.getState();
    const a = rng.fork('es');
    const b = rng.fork('es');
    const c = rng.fork(3);
    expect(rng.getState()).toEqual(before);
    expect(a.getState()).toEqual(b.getState());
    expect(a.getState()).not.toEqual(c.getState());
    expect(a.nextUint32()).not.toBe(rng.nextUint32());
  });

  it('deriveSeed() is pure and spreads neighbouring indices', () => {
    expect(deriveSeed(1, 0)).toBe(deriveSeed(1, 0));
    const seeds = new Set(Array.from({ length: 1000 }, (_, k) => deriveSeed(1, k)));
    expect(seeds.size).toBe(1000);
    expect(deriveSeed(1, 0)).not.toBe(deriveSeed(2, 0));
    for (const s of seeds) expect(Number.isInteger(s) && s >= 0 && s < 2 ** 32).toBe(true);
  });

  it('restoreRng() rejects invalid states', () => {
    expect(() => restoreRng([0, 0, 0, 0])).toThrow(/all zero/);
    expect(() => restoreRng([1, 2, 3])).toThrow(/4 numbers/);
    expect(() => restoreRng([1, 2, 3, -1])).toThrow(/0\.\.2\^32-1/);
    expect(() => restoreRng([1, 2, 3, 0.5])).toThrow(/0\.\.2\^32-1/);
  });
});

const PINNED = { next: 0.5348906284198165, normal: -0.2942599717621727, int: 6 };
