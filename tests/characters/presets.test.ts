import { describe, expect, it } from 'vitest';
import { PRESETS, applyPreset } from '../../src/characters/presets.ts';
import { characterIds } from '../../src/characters/registry.ts';
import { COMMANDS } from '../../src/core/fitness.ts';
import { DEFAULT_SETTINGS, SETTINGS_SCHEMA, cloneSettings, getSetting, validateSettings, withSetting } from '../../src/core/settings.ts';
import { bareSettings, withPreset } from '../fixtures/settings.ts';

describe('presets', () => {
  for (const id of characterIds) {
    for (const command of COMMANDS) {
      it(`${id} × ${command} names real settings with values in range`, () => {
        const value = withPreset(bareSettings(id, command));
        expect(validateSettings(value, characterIds).ok).toBe(true);
        for (const [name, preset] of Object.entries(PRESETS[id][command])) {
          expect(SETTINGS_SCHEMA[name], name).toBeDefined();
          expect(getSetting(value, name)).toBe(preset);
        }
        expect(value.character).toBe(id);
        expect(value.fitness.command).toBe(command);
      });
    }
  }

  it("leaves nothing of one preset behind when another is applied over it (the page's switch of character or command)", () => {
    for (const a of characterIds)
      for (const b of characterIds)
        for (const command of COMMANDS) {
          const over = withPreset(bareSettings(a, 'forward'));
          over.character = b;
          over.fitness.command = command;
          expect(withPreset(over), `${a} → ${b} × ${command}`).toEqual(withPreset(bareSettings(b, command)));
        }
  });

  it('tells a mirrored controller that must turn which way, by the turn input', () => {
    for (const id of characterIds)
      for (const command of ['left', 'right'] as const) {
        const { controller } = withPreset(bareSettings(id, command));
        expect(controller.turnInput, `${id} × ${command}`).toBe(controller.mirror !== 'none');
      }
    expect(withPreset(bareSettings('biped', 'left')).controller).toMatchObject({ mirror: 'swap', neurons: 4, turnInput: true });
    expect(withPreset(bareSettings('biped', 'forward')).controller).toMatchObject({ mirror: 'swap', turnInput: false });
    expect(withPreset(bareSettings('quadruped', 'right')).controller).toMatchObject({ mirror: 'antiphase', turnInput: true });
  });

  it('applies only the names asked for', () => {
    const base = cloneSettings(DEFAULT_SETTINGS);
    const preset = PRESETS.monoped.forward;
    expect(base.character).toBe('monoped');
    expect(Object.keys(preset).length).toBeGreaterThan(1);
    expect(getSetting(base, 'population')).not.toBe(preset.population);
    const r = applyPreset(base, (name) => name === 'population');
    const only = withSetting(base, 'population', preset.population);
    expect(r.ok && only.ok).toBe(true);
    if (!r.ok || !only.ok) return;
    expect(getSetting(r.value, 'population')).toBe(preset.population);
    expect(r.value).toEqual(only.value);
    expect(base).toEqual(cloneSettings(DEFAULT_SETTINGS));
  });

  it('refuses a character without presets, saying which', () => {
    const base = cloneSettings(DEFAULT_SETTINGS);
    base.character = 'hexapod';
    const r = applyPreset(base);
    expect(!r.ok && r.error).toMatch(/no preset for hexapod/);
  });
});
