/**
 * The app's view of the presets (`src/characters/presets.ts`): changing the command or the
 * character loads the preset's fitness weights and episode length into the sliders; the
 * evolution settings of a preset apply too, as in the CLI.
 */
export { PRESETS, applyPreset } from '../characters/presets.ts';
