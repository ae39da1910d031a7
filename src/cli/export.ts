/**
 * `evogait replay … --export motion.glb|motion.bvh`: writes the motion the replay recorded in the
 * format the file's extension names.
 */
import { writeMotion, type MotionFormat } from '../export/format.ts';
import type { Motion } from '../export/motion.ts';
import { writeReplacing } from './output-path.ts';

export interface MotionExport {
  frames: number;
  fps: number;
  bytes: number;
}

export async function exportMotion({ model, frames }: Motion, format: MotionFormat, path: string): Promise<MotionExport> {
  const bytes = await writeMotion(format, model, frames);
  writeReplacing(path, bytes);
  return { frames: frames.qpos.length, fps: 1 / frames.frameTime, bytes: bytes.length };
}
