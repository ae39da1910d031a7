/** The page's presets: the CLI's, less the independent starts, which a page runs once unless asked. */
import { describe, expect, it } from 'vitest';
import { PRESETS } from '../../src/characters/presets.ts';
import { DEFAULT_SETTINGS, cloneSettings, getSetting } from '../../src/core/settings.ts';
import { applyPreset, presetChanges, presetNote } from '../../src/ui/presets.ts';
import { labelOf } from '../../src/ui/setting-labels.ts';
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

  it('say what they changed of what was there, as the panel names it, and nothing else', () => {
    const typed = cloneSettings(DEFAULT_SETTINGS);
    typed.evolution.populationSize = 8;
    typed.fitness.command = 'left';
    const preset = PRESETS.monoped.left;
    expect(preset.population).not.toBe(8);
    const r = applyPreset(typed);
    if (!r.ok) throw new Error(r.error);
    const changes = presetChanges(typed, r.value).split(', ');
    expect(changes).toContain(`population μ ${preset.population} (was 8)`);
    // Exactly the settings whose value moved, each with its new and old value.
    const moved = Object.keys(preset).filter((name) => name !== 'starts' && !Object.is(getSetting(typed, name), preset[name as keyof typeof preset]));
    expect([...changes].sort()).toEqual(moved.map((name) => `${labelOf(name)} ${String(getSetting(r.value, name))} (was ${String(getSetting(typed, name))})`).sort());
    expect(presetNote(typed, r.value)).toBe(`Preset monoped × left applied: ${changes.join(', ')}.`);
    expect(presetNote(r.value, r.value)).toBe('Preset monoped × left applied, which changed nothing.');
  });
});
