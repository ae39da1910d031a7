/** Settings in the page's address: each bad value is reported and left out, the rest apply. */
import { describe, expect, it } from 'vitest';
import { DEFAULT_SETTINGS } from '../../src/core/settings.ts';
import { settingsFromQuery } from '../../src/ui/query.ts';

describe('settings from the address', () => {
  it('reports each bad value and applies the others', () => {
    const q = settingsFromQuery('?population=8&seconds=0&eta=abc&neurons=5&workers=1000&population2=1', DEFAULT_SETTINGS);
    expect(q.settings.evolution.populationSize).toBe(8);
    expect(q.settings.episode.seconds).toBe(DEFAULT_SETTINGS.episode.seconds);
    expect(q.workers).toBeUndefined();
    expect(q.errors).toEqual([
      'seconds must be a number from 0.5 to 120; got 0',
      'eta must be a number from 0 to 10; got "abc"',
      'neurons must be one of 0, 2, 3, 4; got "5"',
      'workers must be an integer from 1 to 64; got 1000',
      "unknown setting 'population2' in the address",
    ]);
  });

  it('takes the last of a value given twice, and says so, the character too', () => {
    const q = settingsFromQuery('?character=biped&character=quadruped&population=8&population=4', DEFAULT_SETTINGS);
    expect(q.settings.character).toBe('quadruped');
    expect(q.settings.evolution.populationSize).toBe(4);
    expect(q.errors).toEqual(["'character' is given 2 times in the address; the last one counts", "'population' is given 2 times in the address; the last one counts"]);
  });

  it('reads numbers as a person writes them: not hex, and not Infinity', () => {
    const q = settingsFromQuery('?population=0x10&seconds=Infinity&eta=1e-2&workers=0x2', DEFAULT_SETTINGS);
    expect(q.errors).toEqual(['population must be an integer from 0 to 10000; got "0x10"', 'seconds must be a number from 0.5 to 120; got "Infinity"', 'workers must be an integer from 1 to 64; got "0x2"']);
    expect(q.workers).toBeUndefined();
    expect(q.settings.fitness.eta).toBe(0.01);
  });

  it('moves the step sizes together, and leaves out one that breaks the whole', () => {
    const together = settingsFromQuery('?min-step-size=0.5&max-step-size=0.8&step-size=0.6', DEFAULT_SETTINGS);
    expect(together.errors).toEqual([]);
    expect(together.settings.evolution).toMatchObject({ minStepSize: 0.5, maxStepSize: 0.8, initialStepSize: 0.6 });
    const broken = settingsFromQuery('?min-step-size=0.5&eta=0.02', DEFAULT_SETTINGS);
    expect(broken.errors).toHaveLength(1);
    expect(broken.errors[0]).toMatch(/^step-size must lie between min-step-size \(0\.5\) and max-step-size \(1\); got 0\.\d+$/);
    expect(broken.settings.fitness.eta).toBe(0.02);
    expect(broken.settings.evolution.minStepSize).toBe(settingsFromQuery('', DEFAULT_SETTINGS).settings.evolution.minStepSize); // the preset's
  });

  it('quotes a long name cut short', () => {
    const q = settingsFromQuery(`?${'x'.repeat(8000)}=1`, DEFAULT_SETTINGS);
    expect(q.errors).toEqual([`unknown setting '${'x'.repeat(40)}…' in the address`]);
  });
});
