/** Run files come from anywhere: damaged ones are refused with a reason, never thrown on. */
import fc from 'fast-check';
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseRunFile } from '../../src/evaluate/run-file.ts';
import { validateSettings } from '../../src/core/settings.ts';

const known = ['monoped', 'biped', 'quadruped'];
const sample = readFileSync(new URL('../fixtures/run-monoped.json', import.meta.url), 'utf8');

describe('run files under fuzzing', () => {
  it('reads the sample run file', () => {
    const r = parseRunFile(sample, known);
    expect(r.ok).toBe(true);
  });

  it('never throws on damaged text', () => {
    fc.assert(
      fc.property(fc.nat(), fc.nat(), fc.string({ maxLength: 8 }), (at, cut, junk) => {
        const i = at % sample.length;
        for (const text of [sample.slice(0, i), sample.slice(0, i) + junk + sample.slice(i + (cut % 5)), junk]) {
          const r = parseRunFile(text, known);
          if (r.ok) expect(validateSettings(r.value.settings, known).ok).toBe(true);
          else expect(r.error.length).toBeGreaterThan(5);
        }
      }),
      { numRuns: 3_000, seed: 8 },
    );
  });

  it('never throws on well-formed JSON with the wrong shapes', () => {
    const base = JSON.parse(sample);
    fc.assert(
      fc.property(fc.constantFrom(...Object.keys(base)), fc.jsonValue(), (key, value) => {
        const r = parseRunFile(JSON.stringify({ ...base, [key]: value }), known);
        if (r.ok) expect(r.value.best.genome.every(Number.isFinite)).toBe(true);
        else expect(r.error.length).toBeGreaterThan(5);
      }),
      { numRuns: 3_000, seed: 9 },
    );
  });
});
