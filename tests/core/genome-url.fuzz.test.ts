/**
 * Property tests of the genome-URL decoder: 100 000 random and mutated fragments in all. It
 * never throws; it either refuses with a reason or returns a genome that passes validation;
 * valid genomes round-trip bit for bit.
 */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { MAX_FRAGMENT_LENGTH, decodeGenomeFragment, encodeGenomeFragment } from '../../src/core/genome-url.ts';
import { DEFAULT_SETTINGS, cloneSettings, validateSettings } from '../../src/core/settings.ts';

/** Any model fingerprint: the format only carries it. */
const MODEL = '0badf00d';

const known = ['monoped', 'biped', 'quadruped'];
const B64URL = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';

function expectSafe(fragment: unknown) {
  const r = decodeGenomeFragment(fragment, known);
  if (r.ok) {
    expect(validateSettings(r.value.settings, known).ok).toBe(true);
    for (const g of r.value.genome) expect(Number.isFinite(g)).toBe(true);
  } else {
    expect(r.error.length).toBeGreaterThan(10);
    expect(r.error).not.toMatch(/undefined|\[object/);
  }
  return r;
}

const genomeArb = fc.float32Array({ minLength: 0, maxLength: 300, noNaN: true, noDefaultInfinity: true });
const settingsArb = fc.record({
  character: fc.constantFrom(...known),
  eta: fc.double({ min: 0, max: 10, noNaN: true }),
  radius: fc.double({ min: 0, max: 5, noNaN: true }),
  neurons: fc.constantFrom(0, 2, 3, 4),
  command: fc.constantFrom('forward', 'left', 'right', 'still'),
});
const toSettings = (s: { character: string; eta: number; radius: number; neurons: number; command: string }) => {
  const out = cloneSettings(DEFAULT_SETTINGS);
  out.character = s.character;
  out.fitness.eta = s.eta;
  out.fitness.radius = s.radius;
  out.controller.neurons = s.neurons as 0 | 2 | 3 | 4;
  out.fitness.command = s.command as 'forward';
  return out;
};
const bits = (a: Float32Array) => Array.from(new Uint32Array(a.buffer, a.byteOffset, a.length));

describe('genome URL decoder under fuzzing', () => {
  it('round-trips valid genomes bit-exactly (20 000 cases)', () => {
    fc.assert(
      fc.property(settingsArb, genomeArb, (s, genome) => {
        const settings = toSettings(s);
        const r = decodeGenomeFragment('#' + encodeGenomeFragment(settings, genome, MODEL), known);
        if (!r.ok) throw new Error(r.error);
        expect(bits(r.value.genome)).toEqual(bits(genome));
        expect(r.value.settings.fitness).toEqual(settings.fitness);
        expect(r.value.settings.controller.neurons).toBe(settings.controller.neurons);
      }),
      { numRuns: 20_000, seed: 1 },
    );
  });

  it('never throws on arbitrary text and junk (30 000 cases)', () => {
    fc.assert(fc.property(fc.oneof(fc.string({ maxLength: 200 }), fc.string({ unit: 'binary', maxLength: 200 })), (text) => void expectSafe(text)), { numRuns: 15_000, seed: 2 });
    fc.assert(fc.property(fc.string({ unit: fc.constantFrom(...B64URL), maxLength: 600 }), (text) => void expectSafe('genome=' + text)), { numRuns: 15_000, seed: 3 });
  });

  it('refuses or validates truncated and bit-flipped fragments (40 000 cases)', () => {
    fc.assert(
      fc.property(settingsArb, genomeArb, fc.nat(), fc.nat(7), (s, genome, at, bit) => {
        const fragment = encodeGenomeFragment(toSettings(s), genome, MODEL);
        const body = fragment.slice('genome='.length);
        // Truncated anywhere.
        const cut = expectSafe('genome=' + body.slice(0, at % (body.length + 1)));
        if (at % (body.length + 1) < body.length) expect(cut.ok).toBe(false);
        // One character altered: the checksum refuses it.
        const i = at % body.length;
        const swapped = B64URL[(B64URL.indexOf(body[i]) + 1 + bit) % 64];
        const flipped = expectSafe('genome=' + body.slice(0, i) + swapped + body.slice(i + 1));
        expect(flipped.ok).toBe(false);
      }),
      { numRuns: 20_000, seed: 4 },
    );
  });

  it('refuses unknown characters, non-finite genes and oversized fragments (10 000 cases)', () => {
    fc.assert(
      fc.property(genomeArb, fc.constantFrom('hexapod', 'snake', '', 'x'.repeat(40)), fc.integer({ min: 0, max: 299 }), fc.constantFrom(NaN, Infinity, -Infinity), (genome, character, at, bad) => {
        const settings = cloneSettings(DEFAULT_SETTINGS);
        const alien = expectSafe(encodeGenomeFragment({ ...settings, character }, genome, MODEL));
        expect(alien.ok).toBe(false);
        if (genome.length > 0) {
          const poisoned = Float32Array.from(genome);
          poisoned[at % genome.length] = bad;
          expect(expectSafe(encodeGenomeFragment(settings, poisoned, MODEL)).ok).toBe(false);
        }
        const oversized = expectSafe('genome=' + 'A'.repeat(MAX_FRAGMENT_LENGTH + (at % 1000)));
        expect(oversized.ok).toBe(false);
      }),
      { numRuns: 5_000, seed: 5 },
    );
  });
});
