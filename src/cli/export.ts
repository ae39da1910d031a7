/**
 * `evogait replay … --export motion.glb|motion.bvh`: replays the genome once more, recording
 * its bodies' poses, and writes them in the format the file's extension names.
 */
import { writeFileSync } from 'node:fs';
import { getCharacter } from '../characters/registry.ts';
import { createCharacterSim } from '../characters/model-xml-node.ts';
import type { Settings } from '../core/settings.ts';
import { writeMotion, type MotionFormat } from '../export/format.ts';
import { describeModel, recordMotion } from '../export/motion.ts';
import { EpisodeRunner } from '../sim/episode.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';

export interface MotionExport {
  frames: number;
  fps: number;
  bytes: number;
}

export async function exportMotion(settings: Settings, genome: Float32Array, format: MotionFormat, path: string, fps?: number): Promise<MotionExport> {
  const spec = getCharacter(settings.character);
  const sim = createCharacterSim(await loadMujoco(), spec);
  try {
    const model = describeModel(sim, spec.id);
    const frames = recordMotion(new EpisodeRunner(sim, spec, settings), genome, fps);
    const bytes = await writeMotion(format, model, frames);
    writeFileSync(path, bytes);
    return { frames: frames.qpos.length, fps: 1 / frames.frameTime, bytes: bytes.length };
  } finally {
    sim.dispose();
  }
}
