import { describe, expect, it } from 'vitest';
import { Traces, activationColour } from '../../src/ui/network-view.ts';

describe('the network view', () => {
  it('keeps the latest samples of each signal, oldest first', () => {
    const traces = new Traces(2);
    for (let t = 0; t < 300; t++) traces.push(t / 100, [t, -t]);
    expect(traces.kept).toBe(256);
    const first = traces.index(0);
    const last = traces.index(traces.kept - 1);
    expect(traces.times[first]).toBeCloseTo(44 / 100);
    expect(traces.times[last]).toBeCloseTo(299 / 100);
    expect([traces.values[0][last], traces.values[1][last]]).toEqual([299, -299]);
    traces.clear();
    expect(traces.kept).toBe(0);
  });

  it('colours activations from blue through grey to orange, clamped, and non-numbers as neutral', () => {
    expect(activationColour(0)).toBe('rgb(214 220 226)');
    expect(activationColour(1)).toBe('rgb(232 106 30)');
    expect(activationColour(-1)).toBe('rgb(38 110 214)');
    expect(activationColour(5)).toBe(activationColour(1));
    expect(activationColour(NaN)).toBe(activationColour(0));
  });
});
