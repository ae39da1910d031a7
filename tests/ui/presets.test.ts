/** The page's presets: the CLI's, less the independent starts, which a page runs once unless asked. */
import { describe, expect, it } from 'vitest';
import { PRESETS } from '../../src/characters/presets.ts';
import { DEFAULT_SETTINGS, cloneSettings, getSetting } from '../../src/core/settings.ts';
import { applyPreset } from '../../src/ui/presets.ts';
import { settingsFromQuery } from '../../src/ui/query.ts';

describe("the page's presets", () => {
  it('apply every setting of the preset but the starts', () => {
    const base = cloneSettings(DEFAULT_SETTINGS);
    const preset = PRESETS.monoped.forward;
    expect(preset.starts).toBeGreaterThan(1); // the CLI's monoped competes starts; the page does not
    const r = applyPreset(base);
    if (!r.ok) throw new Error(r.error);
    for (const [name, value] of Object.entries(preset)) expect(getSetting(r.value, name), name).toBe(name === 'starts' ? 1 : value);
  });

  it('take the starts from the address where it asks for them', () => {
    expect(settingsFromQuery('', DEFAULT_SETTINGS).settings.evolution.starts).toBe(1);
    const q = settingsFromQuery('?starts=3', DEFAULT_SETTINGS);
    expect(q.errors).toEqual([]);
    expect(q.settings.evolution.starts).toBe(3);
    expect(q.settings.evolution.startsGenerations).toBe(PRESETS.monoped.forward['starts-generations']);
  });
});
