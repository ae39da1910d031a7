/**
 * The app's view of the presets (`src/characters/presets.ts`): changing the command or the
 * character loads the preset's fitness weights and episode length into the sliders; the
 * evolution settings of a preset apply too, as in the CLI, but for its independent starts. A
 * page shows its run generation by generation, and competing starts would run as one step of
 * minutes with the chart still; the page starts once, and `?starts=K` asks for more.
 */
import { applyPreset as applyFullPreset } from '../characters/presets.ts';
import type { Result, Settings } from '../core/settings.ts';

/** Settings the page leaves at their own value when it applies a preset. */
const NOT_IN_THE_PAGE = new Set(['starts']);

/** `settings` with the preset of its character and command applied, less the independent starts. */
export function applyPreset(settings: Settings): Result<Settings> {
  return applyFullPreset(settings, (name) => !NOT_IN_THE_PAGE.has(name));
}
