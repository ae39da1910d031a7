import { describe, expect, it } from 'vitest';
import { getCharacter, modelFingerprintOf } from '../../src/characters/registry.ts';
import { encodeGenomeFragment } from '../../src/core/genome-url.ts';
import { geneLayout } from '../../src/core/network.ts';
import { DEFAULT_SETTINGS, cloneSettings } from '../../src/core/settings.ts';
import { characterShape } from '../../src/sim/sensors.ts';
import { quote } from '../../src/core/quote.ts';
import { readPlayerAttributes } from '../../src/widget/attributes.ts';

const attrs = (values: Record<string, string>) => (name: string) => values[name] ?? null;

function fragmentFor(character: string): { fragment: string; genome: Float32Array } {
  const settings = cloneSettings(DEFAULT_SETTINGS);
  settings.character = character;
  const size = geneLayout(characterShape(getCharacter(character), settings.controller.neurons)).size;
  const genome = Float32Array.from({ length: size }, (_, i) => ((i % 7) - 3) / 8);
  return { fragment: encodeGenomeFragment(settings, genome, modelFingerprintOf(settings.character)), genome };
}

describe('the player attributes', () => {
  it('take a fragment, with or without #, or a whole share link, and default the rest', () => {
    const { fragment, genome } = fragmentFor('biped');
    const wrapped = `${fragment.slice(0, 40)}\n      ${fragment.slice(40)}`; // as an editor wraps a long attribute
    for (const form of [fragment, `#${fragment}`, `https://example.org/evogait/#${fragment}`, wrapped]) {
      const r = readPlayerAttributes(attrs({ genome: form }));
      expect(r.ok, form).toBe(true);
      if (!r.ok) continue;
      expect(r.value.character).toBe('biped');
      expect(Array.from(r.value.shared!.genome)).toEqual(Array.from(genome));
      expect(r.value).toMatchObject({ autoplay: false, controls: 'minimal', camera: 'follow' });
    }
    const r = readPlayerAttributes(attrs({ genome: fragment, autoplay: '', controls: 'FULL', camera: 'fixed', character: 'biped' }));
    expect(r.ok && r.value).toMatchObject({ autoplay: true, controls: 'full', camera: 'fixed' });
  });

  it('show a character standing without a genome', () => {
    const r = readPlayerAttributes(attrs({ character: 'quadruped' }));
    for (const written of ['Quadruped', ' quadruped\n']) expect(readPlayerAttributes(attrs({ character: written })), written).toEqual(r);
    expect(r.ok && r.value.shared).toBeUndefined();
    expect(r.ok && r.value.character).toBe('quadruped');
  });

  it('say why they are refused, quoting what was given, cut short', () => {
    const { fragment } = fragmentFor('monoped');
    const cases: [Record<string, string>, string | RegExp][] = [
      [{}, /^give a genome .* or a character/],
      [{ genome: 'AAAA*' }, /^genome: .*characters that base64url does not use/],
      [{ genome: fragment.slice(0, -6) }, /^genome: .*(truncated|checksum)/],
      [{ genome: fragment, character: 'biped' }, 'the genome is for the monoped, but character says biped'],
      [{ character: 'cat' }, 'character must be one of monoped, biped, quadruped; got "cat"'],
      [{ character: 'monoped', controls: 'all' }, 'controls must be none, minimal, full; got "all"'],
      [{ character: 'monoped', camera: 'x'.repeat(100) }, `camera must be follow, fixed; got "${'x'.repeat(40)}…"`],
    ];
    for (const [values, why] of cases) {
      const r = readPlayerAttributes(attrs(values));
      expect(r.ok, JSON.stringify(values)).toBe(false);
      if (!r.ok) expect(r.error).toMatch(why);
    }
  });

  it('quote markup as JSON text', () => {
    expect(quote('<img src=x onerror="alert(1)">')).toBe('"<img src=x onerror=\\"alert(1)\\">"');
  });
});
