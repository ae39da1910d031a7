/**
 * The motion export formats, told apart by file extension, and one call that writes either.
 */
import { quote } from '../core/quote.ts';
import type { Result } from '../core/settings.ts';
import { writeBvh } from './bvh.ts';
import type { MotionFrames, MotionModel } from './motion.ts';

export type MotionFormat = 'glb' | 'bvh';

export const MOTION_FORMATS: Record<MotionFormat, { label: string; mime: string }> = {
  glb: { label: 'glTF 2.0 binary', mime: 'model/gltf-binary' },
  bvh: { label: 'BVH motion capture', mime: 'application/octet-stream' },
};

/** The format a file name asks for by its extension, or why none fits. */
export function motionFormatOf(path: string): Result<MotionFormat> {
  const ext = /\.([^./\\]+)$/.exec(path)?.[1]?.toLowerCase();
  if (ext === 'glb' || ext === 'bvh') return { ok: true, value: ext };
  const known = Object.keys(MOTION_FORMATS).map((f) => `.${f}`).join(' or ');
  // An extension with an unseen character (a trailing space) is quoted, so the message shows it.
  const shown = ext && (/^\w+$/.test(ext) ? `.${ext}` : quote(`.${ext}`));
  return { ok: false, error: ext ? `cannot export motion as ${shown}: give a file ending in ${known}` : `${path} has no extension: give a file ending in ${known}` };
}

export async function writeMotion(format: MotionFormat, model: MotionModel, frames: MotionFrames): Promise<Uint8Array> {
  // Loaded when first asked for: glTF Transform need not weigh on the page's first load.
  if (format === 'glb') return (await import('./gltf.ts')).writeGlb(model, frames);
  return new TextEncoder().encode(writeBvh(model, frames));
}
