/**
 * The widget's entry, built as `evogait-player.js`: defines `<evogait-player>` once (a page
 * that loads the module twice keeps the first definition).
 */
import { EvogaitPlayer } from './player.ts';

export { EvogaitPlayer };
export const TAG = 'evogait-player';

if (!customElements.get(TAG)) customElements.define(TAG, EvogaitPlayer);

declare global {
  interface HTMLElementTagNameMap {
    'evogait-player': EvogaitPlayer;
  }
}
