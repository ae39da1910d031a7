import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { guidedBatches, splitBatches } from '../../src/evaluate/protocol.ts';

describe('guidedBatches', () => {
  it('hands out every item exactly once, in batches that never grow', () => {
    fc.assert(
      fc.property(fc.integer({ min: 0, max: 600 }), fc.integer({ min: 1, max: 16 }), (n, workers) => {
        const items = Array.from({ length: n }, (_, i) => i);
        const batches = guidedBatches(items, workers);
        expect(batches.flat().sort((a, b) => a - b)).toEqual(items);
        for (let k = 1; k < batches.length; k++) expect(batches[k].length).toBeLessThanOrEqual(batches[k - 1].length);
        if (n > 0) expect(batches.at(-1)).toHaveLength(1);
      }),
    );
  });

  it('sends 100 individuals to 2 workers in 14 batches, from 25 down to single ones', () => {
    const sizes = guidedBatches(Array.from({ length: 100 }, (_, i) => i), 2).map((b) => b.length);
    expect(sizes).toEqual([25, 19, 14, 11, 8, 6, 5, 3, 3, 2, 1, 1, 1, 1]);
  });

  it('spreads each batch over the population, not over one family of siblings', () => {
    const [first] = guidedBatches(Array.from({ length: 100 }, (_, i) => i), 2);
    // Every tenth of the population has some of the first batch's 25 (siblings sit side by side).
    const tenths = new Set(first.map((i) => Math.floor(i / 10)));
    expect(tenths.size).toBe(10);
  });
});

describe('splitBatches', () => {
  it('splits strided into at most `count` nearly equal batches', () => {
    expect(splitBatches([0, 1, 2, 3, 4, 5, 6], 3)).toEqual([
      [0, 3, 6],
      [1, 4],
      [2, 5],
    ]);
    expect(splitBatches([0, 1], 5)).toEqual([[0], [1]]);
  });
});
