/**
 * How the pools cut a call into batches: every item exactly once, batch sizes within one of
 * each other, and with cost estimates the dearest handed out first.
 */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { splitBatches } from '../../src/evaluate/protocol.ts';

const costArb = fc.oneof(fc.double({ noNaN: false }), fc.constant(Number.NaN), fc.constant(-Infinity));

function expectPartition(items: readonly { id: number }[], batches: { id: number }[][], count: number) {
  expect(batches.flat().map((b) => b.id).sort((a, b) => a - b)).toEqual(items.map((i) => i.id));
  expect(batches.length).toBe(Math.min(count, items.length));
  const sizes = batches.map((b) => b.length);
  if (sizes.length) expect(Math.max(...sizes) - Math.min(...sizes)).toBeLessThanOrEqual(1);
}

describe('splitBatches', () => {
  it('without costs strides the items, so siblings (neighbours) land in different batches', () => {
    const items: { id: number; cost?: number }[] = Array.from({ length: 10 }, (_, id) => ({ id }));
    expect(splitBatches(items, 4).map((b) => b.map((i) => i.id))).toEqual([[0, 4, 8], [1, 5, 9], [2, 6], [3, 7]]);
  });

  it('with costs cuts the items sorted dearest first, a failed (NaN) one last, ties in the given order', () => {
    const costs = [1, 5, Number.NaN, 5, 3, -2, 8];
    const items = costs.map((cost, id) => ({ id, cost }));
    expect(splitBatches(items, 3).map((b) => b.map((i) => i.id))).toEqual([[6, 1, 3], [4, 0], [5, 2]]);
  });

  it('strides when only some items carry a cost', () => {
    const items: { id: number; cost?: number }[] = [{ id: 0, cost: 1 }, { id: 1 }, { id: 2, cost: 9 }];
    expect(splitBatches(items, 2).map((b) => b.map((i) => i.id))).toEqual([[0, 2], [1]]);
  });

  it('always partitions the items into nearly equal batches, with costs sorted across the batches', () => {
    fc.assert(
      fc.property(fc.array(fc.option(costArb, { nil: undefined }), { maxLength: 200 }), fc.integer({ min: 1, max: 80 }), fc.boolean(), (raw, count, allCosted) => {
        const items = raw.map((cost, id) => (allCosted ? { id, cost: cost ?? 0 } : { id, cost }));
        const batches = splitBatches(items, count);
        expectPartition(items, batches, count);
        if (allCosted) {
          const key = (c: number | undefined) => (Number.isNaN(c) ? -Infinity : c!);
          const order = batches.flat().map((i) => key(i.cost));
          for (let k = 1; k < order.length; k++) expect(order[k]).toBeLessThanOrEqual(order[k - 1]);
        }
      }),
      { numRuns: 500 },
    );
  });
});
