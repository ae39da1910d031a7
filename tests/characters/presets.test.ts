import { describe, expect, it } from 'vitest';
import { PRESETS, applyPreset } from '../../src/characters/presets.ts';
import { characterIds } from '../../src/characters/registry.ts';
import { COMMANDS } from '../../src/core/fitness.ts';
import { DEFAULT_SETTINGS, SETTINGS_SCHEMA, cloneSettings, getSetting, validateSettings } from '../../src/core/settings.ts';

describe('presets', () => {
  for (const id of characterIds) {
    for (const command of COMMANDS) {
      it(`${id} × ${command} names real settings with values in range`, () => {
        const base = cloneSettings(DEFAULT_SETTINGS);
        base.character = id;
        base.fitness.command = command;
        const r = applyPreset(base);
        if (!r.ok) throw new Error(r.error);
        expect(validateSettings(r.value, characterIds).ok).toBe(true);
        for (const [name, value] of Object.entries(PRESETS[id][command])) {
          expect(SETTINGS_SCHEMA[name], name).toBeDefined();
          expect(getSetting(r.value, name)).toBe(value);
        }
        expect(r.value.character).toBe(id);
        expect(r.value.fitness.command).toBe(command);
      });
    }
  }

  it("leaves nothing of one preset behind when another is applied over it (the page's switch of character or command)", () => {
    const fresh = (id: string, command: (typeof COMMANDS)[number]) => {
      const base = cloneSettings(DEFAULT_SETTINGS);
      base.character = id;
      base.fitness.command = command;
      return base;
    };
    const applied = (s: ReturnType<typeof fresh>) => {
      const r = applyPreset(s);
      if (!r.ok) throw new Error(r.error);
      return r.value;
    };
    for (const a of characterIds)
      for (const b of characterIds)
        for (const command of COMMANDS) {
          const over = applied(fresh(a, 'forward'));
          over.character = b;
          over.fitness.command = command;
          expect(applied(over), `${a} → ${b} × ${command}`).toEqual(applied(fresh(b, command)));
        }
  });

  it('applies only the names asked for', () => {
    const base = cloneSettings(DEFAULT_SETTINGS);
    const r = applyPreset(base, (name) => name === 'eta');
    expect(r.ok && r.value.evolution).toEqual(base.evolution);
  });

  it('refuses a character without presets, saying which', () => {
    const base = cloneSettings(DEFAULT_SETTINGS);
    base.character = 'hexapod';
    const r = applyPreset(base);
    expect(!r.ok && r.error).toMatch(/no preset for hexapod/);
  });
});
