/**
 * The "Embed" button's HTML: a module script that loads `<evogait-player>` from this site (the
 * built `evogait-player.js` beside the app) and the element with the genome's fragment and a
 * fallback text, to paste into any page. Attribute values are escaped, though a fragment is base64url anyway.
 */
import { modelFingerprintOf } from '../characters/registry.ts';
import { encodeGenomeFragment } from '../core/genome-url.ts';
import type { Settings } from '../core/settings.ts';

export const WIDGET_MODULE = 'evogait-player.js';

/**
 * Shown until the module defines the element, and for good if it cannot (a wrong address, a
 * host without CORS headers, a blocked script): the player draws in its shadow root, which
 * leaves this text out once it is upgraded.
 */
export const EMBED_FALLBACK = `Loading the evolved gait… If this stays, this page could not load ${WIDGET_MODULE} (the browser's console says why).`;

function attribute(value: string): string {
  return value.replace(/&/g, '&amp;').replace(/"/g, '&quot;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
}

/** The snippet for `genome` evaluated under `settings`, with the module found relative to `pageUrl`. */
export function embedSnippet(pageUrl: string, settings: Settings, genome: Float32Array, controls: 'none' | 'minimal' | 'full' = 'minimal'): string {
  const url = new URL(WIDGET_MODULE, pageUrl);
  url.search = url.hash = '';
  return [
    `<script type="module" src="${attribute(url.href)}"></script>`,
    `<evogait-player genome="${attribute(encodeGenomeFragment(settings, genome, modelFingerprintOf(settings.character)))}" autoplay controls="${controls}">${EMBED_FALLBACK}</evogait-player>`,
  ].join('\n');
}
