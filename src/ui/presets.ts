/**
 * The app's view of the presets (`src/characters/presets.ts`): changing the command or the
 * character loads the preset's fitness weights and episode length into the sliders; the
 * evolution settings of a preset apply too, as in the CLI, but for its independent starts. A
 * page shows its run generation by generation, and competing starts would run as one step of
 * minutes with the chart still; the page starts once, and `?starts=K` asks for more.
 */
import { applyPreset as applyFullPreset } from '../characters/presets.ts';
import { SETTINGS_SCHEMA, getSetting, type Result, type Settings } from '../core/settings.ts';
import { labelOf } from './setting-labels.ts';

/** Settings the page leaves at their own value when it applies a preset. */
const NOT_IN_THE_PAGE = new Set(['starts']);

/** `settings` with the preset of its character and command applied, less the independent starts. */
export function applyPreset(settings: Settings): Result<Settings> {
  return applyFullPreset(settings, (name) => !NOT_IN_THE_PAGE.has(name));
}

/**
 * What applying a preset changed, named as the panel labels it ("population μ 50 (was 8)");
 * '' for nothing. A preset overwrites values the person typed: the page names them.
 */
export function presetChanges(before: Settings, after: Settings): string {
  const changes: string[] = [];
  for (const name of Object.keys(SETTINGS_SCHEMA)) {
    const was = getSetting(before, name);
    const now = getSetting(after, name);
    if (!Object.is(was, now)) changes.push(`${labelOf(name)} ${String(now)} (was ${String(was)})`);
  }
  return changes.join(', ');
}

/** The page's line on a preset applied over `before`: what it changed, if anything. */
export function presetNote(before: Settings, after: Settings): string {
  const changes = presetChanges(before, after);
  return `Preset ${after.character} × ${after.fitness.command} applied${changes ? `: ${changes}` : ', which changed nothing'}.`;
}
