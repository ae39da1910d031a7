import { describe, expect, it } from 'vitest';
import { DEFAULT_SETTINGS, EPISODE_SETTING_NAMES, checkSetting, validateSettings, withSetting, withSettings } from '../../src/core/settings.ts';

describe('settings', () => {
  it('accepts the defaults', () => {
    const r = validateSettings(DEFAULT_SETTINGS, ['monoped', 'biped', 'quadruped']);
    expect(r).toEqual({ ok: true, value: DEFAULT_SETTINGS });
  });

  it('names the setting and its range when a value is out of range', () => {
    expect(checkSetting('eta', -1)).toEqual({ ok: false, error: 'eta must be a number from 0 to 10; got -1' });
    expect(checkSetting('population', 2.5)).toEqual({ ok: false, error: 'population must be an integer from 0 to 10000; got 2.5' });
    expect(checkSetting('neurons', 5)).toEqual({ ok: false, error: 'neurons must be one of 0, 2, 3, 4; got 5' });
    expect(checkSetting('speed', 'fast')).toMatchObject({ ok: false, error: expect.stringMatching(/^speed must be a number from 0 to 5; got "fast"/) });
    expect(checkSetting('nope', 1)).toEqual({ ok: false, error: "unknown setting 'nope'" });
  });

  it('parses strings from flags and URLs', () => {
    expect(checkSetting('speed', '0.75')).toEqual({ ok: true, value: 0.75 });
    expect(checkSetting('neurons', '2')).toEqual({ ok: true, value: 2 });
    expect(checkSetting('eligibility', 'false')).toEqual({ ok: true, value: false });
  });

  it('refuses non-finite numbers', () => {
    for (const v of [NaN, Infinity, -Infinity, '', null, undefined]) expect(checkSetting('radius', v).ok).toBe(false);
    // Quoted as given: a number as written, not JSON's null; a long value cut short.
    expect(checkSetting('eta', Infinity)).toEqual({ ok: false, error: 'eta must be a number from 0 to 10; got Infinity' });
    expect(checkSetting('eta', '1e309')).toEqual({ ok: false, error: 'eta must be a number from 0 to 10; got "1e309"' });
    expect(checkSetting('eta', 'x'.repeat(8000))).toEqual({ ok: false, error: `eta must be a number from 0 to 10; got "${'x'.repeat(40)}…"` });
  });

  it('changes one setting in a copy and checks cross-field rules', () => {
    const r = withSetting(DEFAULT_SETTINGS, 'speed', 1);
    expect(r.ok && r.value.fitness.speed).toBe(1);
    expect(DEFAULT_SETTINGS.fitness.speed).toBe(0.5);
    expect(withSetting(DEFAULT_SETTINGS, 'min-step-size', 2)).toEqual({ ok: false, error: 'min-step-size (2) must not exceed max-step-size (1)' });
  });

  it('rejects malformed settings objects with a reason', () => {
    expect(validateSettings(null)).toEqual({ ok: false, error: 'settings must be an object' });
    expect(validateSettings({ ...DEFAULT_SETTINGS, character: 'hexapod' }, ['monoped'])).toEqual({ ok: false, error: 'character must be one of monoped; got "hexapod"' });
    const { fitness: _f, ...noFitness } = DEFAULT_SETTINGS;
    expect(validateSettings(noFitness)).toEqual({ ok: false, error: 'settings.fitness must be an object' });
    const missing = { ...DEFAULT_SETTINGS, fitness: { ...DEFAULT_SETTINGS.fitness, eta: undefined } };
    expect(validateSettings(missing)).toEqual({ ok: false, error: 'setting eta is missing' });
  });

  it('reads a saved value only in its own type: text is for flags and addresses', () => {
    const saved = (section: 'episode' | 'controller', key: string, value: unknown) => validateSettings({ ...DEFAULT_SETTINGS, [section]: { ...DEFAULT_SETTINGS[section], [key]: value } });
    expect(saved('episode', 'seconds', '10')).toEqual({ ok: false, error: 'seconds must be a number; got "10"' });
    expect(saved('controller', 'neurons', '3')).toEqual({ ok: false, error: 'neurons must be one of 0, 2, 3, 4; got "3"' });
    expect(saved('controller', 'eligibility', 'true')).toEqual({ ok: false, error: 'eligibility must be true or false; got "true"' });
    expect(saved('controller', 'eligibility', 1)).toEqual({ ok: false, error: 'eligibility must be true or false; got 1' });
    expect(saved('episode', 'seconds', 10).ok && saved('controller', 'neurons', 3).ok && saved('controller', 'eligibility', false).ok).toBe(true);
    expect(withSetting(DEFAULT_SETTINGS, 'seconds', '10')).toMatchObject({ ok: true, value: { episode: { seconds: 10 } } });
  });

  it('moves settings bound to each other together, and refuses a population of one', () => {
    const steps = [['min-step-size', 0.5], ['max-step-size', 0.8], ['step-size', 0.6]] as const;
    expect(withSetting(DEFAULT_SETTINGS, 'min-step-size', 0.5)).toEqual({ ok: false, error: 'step-size must lie between min-step-size (0.5) and max-step-size (1); got 0.1' });
    expect(withSettings(DEFAULT_SETTINGS, steps)).toMatchObject({ ok: true, value: { evolution: { minStepSize: 0.5, maxStepSize: 0.8, initialStepSize: 0.6 } } });
    expect(withSettings(DEFAULT_SETTINGS, [['min-step-size', 0.5], ['max-step-size', 0.1], ['step-size', 0.3]])).toEqual({ ok: false, error: 'min-step-size (0.5) must not exceed max-step-size (0.1)' });
    expect(withSettings(DEFAULT_SETTINGS, [...steps, ['eta', -1]])).toEqual({ ok: false, error: 'eta must be a number from 0 to 10; got -1' });
    expect(withSetting(DEFAULT_SETTINGS, 'population', 1)).toEqual({ ok: false, error: "population must be 0 (the character's default) or at least 2; got 1" });
    expect(withSetting(DEFAULT_SETTINGS, 'population', 2).ok && withSetting(DEFAULT_SETTINGS, 'population', 0).ok).toBe(true);
  });

  it('knows which settings change an episode', () => {
    expect(EPISODE_SETTING_NAMES).toContain('eta');
    expect(EPISODE_SETTING_NAMES).toContain('neurons');
    expect(EPISODE_SETTING_NAMES).not.toContain('population');
    expect(EPISODE_SETTING_NAMES).not.toContain('seed');
  });
});

describe('settings added after version 1', () => {
  it('take their default when a saved run predates them, and are still range-checked', () => {
    const old = JSON.parse(JSON.stringify(DEFAULT_SETTINGS));
    delete old.evolution.trials;
    const r = validateSettings(old);
    expect(r.ok && r.value.evolution.trials).toBe(1);
    old.evolution.trials = 11;
    const bad = validateSettings(old);
    expect(bad.ok).toBe(false);
    expect(!bad.ok && bad.error).toMatch(/trials.*1.*10/);
    old.evolution.trials = 3;
    delete old.controller.tiltGain;
    const before = validateSettings(old);
    expect(before.ok && before.value.controller.tiltGain).toBe(1);
    old.controller.tiltGain = 0.5;
    expect(validateSettings(old)).toMatchObject({ ok: false, error: expect.stringMatching(/tilt-gain.*1.*20/) });
    delete old.evolution.stallWindow;
    expect(validateSettings(old).ok).toBe(false);
  });
});
