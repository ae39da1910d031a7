import { describe, expect, it } from 'vitest';
import { decodeGenomeFragment } from '../../src/core/genome-url.ts';
import { DEFAULT_SETTINGS } from '../../src/core/settings.ts';
import { EMBED_FALLBACK, embedSnippet } from '../../src/ui/embed.ts';

describe('the embed snippet', () => {
  it('loads the module beside the app and carries the genome, which decodes to the same genes', () => {
    const genome = Float32Array.from([0.5, -1.25, 3]);
    const snippet = embedSnippet('https://example.org/evogait/index.html?population=8#genome=old', DEFAULT_SETTINGS, genome);
    const [script, player] = snippet.split('\n');
    expect(script).toBe('<script type="module" src="https://example.org/evogait/evogait-player.js"></script>');
    const [, fragment, fallback] = /^<evogait-player genome="([^"]+)" autoplay controls="minimal">([^<]+)<\/evogait-player>$/.exec(player)!;
    expect(fallback).toBe(EMBED_FALLBACK);
    expect(fallback).toContain('evogait-player.js');
    const decoded = decodeGenomeFragment(fragment);
    expect(decoded.ok && Array.from(decoded.value.genome)).toEqual([0.5, -1.25, 3]);
  });

  it('escapes what it puts in attributes', () => {
    expect(embedSnippet('https://example.org/a"b/', DEFAULT_SETTINGS, new Float32Array(1))).toContain('src="https://example.org/a%22b/evogait-player.js"');
  });
});
