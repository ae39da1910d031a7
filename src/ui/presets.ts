/**
 * Presets per character × command (paper §5: presets instead of hand-tuning): the fitness
 * weights and the episode length a run starts from. Data only; the values are the defaults for
 * now, to be replaced by tuned ones as runs find them. Keys are settings-schema names.
 */
import { characterIds } from '../characters/registry.ts';
import type { CharacterId } from '../characters/types.ts';
import { COMMANDS, type Command } from '../core/fitness.ts';
import { DEFAULT_SETTINGS, getSetting, withSetting, type Result, type Settings } from '../core/settings.ts';

/** The settings a preset sets; everything else (ES settings, seed, CPG size) is left alone. */
export const PRESET_SETTINGS = ['eta', 'radius', 'max-steps', 'speed', 'turn-radius', 'seconds', 'fall-factor'] as const;

export type Preset = Readonly<Record<(typeof PRESET_SETTINGS)[number], number>>;

const DEFAULT_PRESET: Preset = Object.fromEntries(PRESET_SETTINGS.map((name) => [name, getSetting(DEFAULT_SETTINGS, name) as number])) as Preset;

export const PRESETS: Readonly<Record<CharacterId, Readonly<Record<Command, Preset>>>> = Object.fromEntries(
  characterIds.map((id) => [id, Object.fromEntries(COMMANDS.map((command) => [command, DEFAULT_PRESET]))]),
) as Record<CharacterId, Record<Command, Preset>>;

/** `settings` with the preset of its character and command applied. */
export function applyPreset(settings: Settings): Result<Settings> {
  const preset = PRESETS[settings.character as CharacterId]?.[settings.fitness.command];
  if (!preset) return { ok: false, error: `no preset for ${settings.character} × ${settings.fitness.command}` };
  let next = settings;
  for (const name of PRESET_SETTINGS) {
    const r = withSetting(next, name, preset[name]);
    if (!r.ok) return r;
    next = r.value;
  }
  return { ok: true, value: next };
}
