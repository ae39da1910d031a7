/** Settings of any origin (sliders, flags, the URL, a file) are checked, never trusted. */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { DEFAULT_SETTINGS, SETTINGS_SCHEMA, checkSetting, validateSettings, withSetting } from '../../src/core/settings.ts';

const names = Object.keys(SETTINGS_SCHEMA);

describe('settings under fuzzing', () => {
  it('checkSetting never throws, and a refusal names the setting and its allowed values', () => {
    fc.assert(
      fc.property(fc.constantFrom(...names), fc.anything(), (name, value) => {
        const r = checkSetting(name, value);
        if (!r.ok) expect(r.error.startsWith(`${name} must be`)).toBe(true);
        else {
          const next = withSetting(DEFAULT_SETTINGS, name, value);
          if (next.ok) expect(validateSettings(next.value).ok).toBe(true);
        }
      }),
      { numRuns: 20_000, seed: 6 },
    );
  });

  it('validateSettings never throws on arbitrary objects, and accepts only what it can return', () => {
    const mutated = fc.record({ section: fc.constantFrom('controller', 'episode', 'fitness', 'evolution'), key: fc.string(), value: fc.anything() });
    fc.assert(
      fc.property(fc.oneof(fc.anything(), mutated.map(({ section, key, value }) => {
        const copy = JSON.parse(JSON.stringify(DEFAULT_SETTINGS));
        const sec = copy[section] as Record<string, unknown>;
        const keys = Object.keys(sec);
        sec[keys.includes(key) ? key : keys[key.length % keys.length]] = value;
        return copy;
      })), (input) => {
        const r = validateSettings(input, ['monoped', 'biped', 'quadruped']);
        // What it accepts is settled: validating it again changes nothing.
        if (r.ok) expect(validateSettings(r.value, ['monoped', 'biped', 'quadruped'])).toEqual(r);
        else expect(r.error.length).toBeGreaterThan(5);
      }),
      { numRuns: 20_000, seed: 7 },
    );
  });
});
