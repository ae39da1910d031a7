/**
 * Settings in the page's query string, by their schema names (`?population=8&seconds=2`), plus
 * `character` and `workers`: handy for links to a set-up and for the browser tests. Every value
 * is checked against the schema; a bad one is reported and left out.
 */
import { isCharacterId, characterIds } from '../characters/registry.ts';
import { cut, quote } from '../core/quote.ts';
import { SETTINGS_SCHEMA, checkSetting, cloneSettings, withSetting, withSettings, type Settings } from '../core/settings.ts';
import { applyPreset } from './presets.ts';
import { checkWorkers } from './session.ts';

export interface QuerySettings {
  settings: Settings;
  workers: number | undefined;
  /** One line per value refused. */
  errors: string[];
}

export function settingsFromQuery(search: string, base: Settings): QuerySettings {
  const params = new URLSearchParams(search);
  let settings = cloneSettings(base);
  let workers: number | undefined;
  const errors: string[] = [];
  // A name given twice takes its last value, and says so.
  const names = [...new Set(params.keys())];
  for (const name of names) if (params.getAll(name).length > 1) errors.push(`'${cut(name)}' is given ${params.getAll(name).length} times in the address; the last one counts`);
  const last = (name: string) => params.getAll(name).at(-1) ?? null;
  const character = last('character');
  if (character !== null) {
    if (isCharacterId(character)) settings.character = character;
    else errors.push(`character must be one of ${characterIds.join(', ')}; got ${quote(character)}`);
  }
  const command = last('command');
  if (command !== null) {
    const r = withSetting(settings, 'command', command);
    if (r.ok) settings = r.value;
    else errors.push(r.error);
  }
  // The preset of the character × command first, so that explicit values below override it.
  const preset = applyPreset(settings);
  if (preset.ok) settings = preset.value;
  const values: [string, string][] = [];
  for (const name of names) {
    if (name === 'character' || name === 'command') continue;
    const value = last(name)!;
    if (name === 'workers') {
      const n = checkWorkers(value);
      if (n.ok) workers = n.value;
      else errors.push(n.error);
    } else if (!(name in SETTINGS_SCHEMA)) errors.push(`unknown setting '${cut(name)}' in the address`);
    else {
      const r = checkSetting(name, value);
      if (r.ok) values.push([name, value]);
      else errors.push(r.error);
    }
  }
  // Together, so that settings bound to each other (the step sizes) may move together; where the
  // whole does not hold, each is tried on its own and the ones that break it are left out.
  const together = withSettings(settings, values);
  if (together.ok) settings = together.value;
  else {
    for (const [name, value] of values) {
      const r = withSetting(settings, name, value);
      if (r.ok) settings = r.value;
      else errors.push(r.error);
    }
  }
  return { settings, workers, errors };
}
