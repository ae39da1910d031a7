/**
 * Share links: the genome and every setting that changes its episode, in the URL fragment
 * (`#genome=…`, src/core/genome-url.ts), so it never reaches a server. Reading one never
 * throws: it gives the genome or a reason a person can read.
 */
import { characterIds, getCharacter, modelChangeOf, modelFingerprintOf } from '../characters/registry.ts';
import { checkGenome, decodeGenomeFragment, encodeGenomeFragment, type SharedGenome } from '../core/genome-url.ts';
import type { Result, Settings } from '../core/settings.ts';
import { controllerShape } from '../sim/sensors.ts';

/** The page's address (without query or fragment) with the genome's fragment. */
export function shareLink(pageUrl: string, settings: Settings, genome: Float32Array): string {
  const url = new URL(pageUrl);
  url.search = '';
  url.hash = encodeGenomeFragment(settings, genome, modelFingerprintOf(settings.character));
  return url.href;
}

/** The genome in a fragment, checked against its character's network shape. */
export function readLink(hash: string): Result<SharedGenome> {
  const decoded = decodeGenomeFragment(hash, characterIds);
  if (!decoded.ok) return decoded;
  const { settings, genome } = decoded.value;
  const problem = checkGenome(controllerShape(getCharacter(settings.character), settings.controller), genome);
  return problem ? { ok: false, error: `the genome link does not fit its character: ${problem}` } : decoded;
}

/**
 * A notice for a gait from a link or a file made on another version of its character's model
 * (its fingerprint differs from this build's), or '' where it was made on this one or does not say.
 */
export function modelNotice(character: string, recorded: string | undefined): string {
  const changed = modelChangeOf(character, recorded);
  return changed ? `Note: ${changed}.` : '';
}

/** Copies `text`; false where the page may not write the clipboard (the link is then shown to copy by hand). */
export async function copyText(text: string): Promise<boolean> {
  try {
    await navigator.clipboard.writeText(text);
    return true;
  } catch {
    return false;
  }
}
