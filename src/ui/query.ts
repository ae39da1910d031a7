/**
 * Settings in the page's query string, by their schema names (`?population=8&seconds=2`), plus
 * `character` and `workers`: handy for links to a set-up and for the browser tests. Every value
 * goes through `withSetting`; a bad one is reported and left out.
 */
import { isCharacterId, characterIds } from '../characters/registry.ts';
import { SETTINGS_SCHEMA, cloneSettings, withSetting, type Settings } from '../core/settings.ts';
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
  const character = params.get('character');
  if (character !== null) {
    if (isCharacterId(character)) settings.character = character;
    else errors.push(`character must be one of ${characterIds.join(', ')}; got ${JSON.stringify(character)}`);
  }
  const command = params.get('command');
  if (command !== null) {
    const r = withSetting(settings, 'command', command);
    if (r.ok) settings = r.value;
    else errors.push(r.error);
  }
  // The preset of the character × command first, so that explicit values below override it.
  const preset = applyPreset(settings);
  if (preset.ok) settings = preset.value;
  for (const [name, value] of params) {
    if (name === 'character' || name === 'command') continue;
    if (name === 'workers') {
      const n = checkWorkers(value);
      if (n.ok) workers = n.value;
      else errors.push(n.error);
      continue;
    }
    if (!(name in SETTINGS_SCHEMA)) {
      errors.push(`unknown setting '${name}' in the address`);
      continue;
    }
    const r = withSetting(settings, name, value);
    if (r.ok) settings = r.value;
    else errors.push(r.error);
  }
  return { settings, workers, errors };
}
