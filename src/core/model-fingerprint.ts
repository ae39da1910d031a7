/**
 * Which version of a character's model a genome was evolved on. A gait is a pure function of
 * (genome, settings, model): edit the MJCF and the same genome moves differently (session 8
 * narrowed the biped's hips, and every biped link made before replays as another gait). Links
 * and run files carry this fingerprint, so a replay can say so instead of silently showing
 * something else.
 *
 * CRC-32 of the MJCF without its comments and with its whitespace collapsed: a comment or an
 * indentation does not change the physics, and the same file read on Windows (CRLF) or fetched
 * by a page gives the same fingerprint.
 */
import { crc32 } from './crc32.ts';

/** Eight hex digits. */
export function modelFingerprint(xml: string): string {
  const physics = xml.replace(/<!--[\s\S]*?-->/g, ' ').replace(/\s+/g, ' ').trim();
  return crc32(new TextEncoder().encode(physics)).toString(16).padStart(8, '0');
}

export const FINGERPRINT_PATTERN = /^[0-9a-f]{8}$/;

/**
 * A sentence for a person when `recorded` (what a link or run file says, if anything) is not
 * the model this build has, nor one of the `equivalent` versions that step the same; undefined
 * when they match or nothing was recorded.
 */
export function modelMismatch(character: string, current: string, recorded: string | undefined, equivalent: readonly string[] = []): string | undefined {
  if (recorded === undefined || recorded === current || equivalent.includes(recorded)) return undefined;
  return `it was evolved on another version of the ${character} model (fingerprint ${recorded}; this evogait's is ${current}), so it may move differently than it did then`;
}
