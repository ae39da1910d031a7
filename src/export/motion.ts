/**
 * A replayed episode as plain data for the motion writers (glTF, BVH): the character's body
 * tree, joints and drawable geoms read once from the MjModel (`describeModel`), and per
 * recorded frame the bodies' world poses and the joint coordinates (`recordMotion`).
 *
 * The writers take only these values, never MuJoCo, so they run unchanged in the browser and
 * under Node. Frames are taken every `stride` physics steps from the very episode the
 * evaluation runs (`EpisodeRunner.run`), so an export is as deterministic as a replay.
 */
import type { EpisodeRunner } from '../sim/episode.ts';
import type { Sim } from '../sim/sim.ts';
import { geomTypes, isVisibleGeom, readGeoms, shapeGeometry } from '../render/geometry.ts';

/** Frames per second the writers aim at by default: the usual rate of animation software. */
export const DEFAULT_MOTION_FPS = 60;

export type JointKind = 'free' | 'ball' | 'slide' | 'hinge';

export interface MotionBody {
  name: string;
  /** Parent body index, -1 for the world. Index 0 (the world) is not in the list. */
  parent: number;
  /** Rest offset in the parent's frame (body_pos, m) and rest orientation (body_quat, w x y z). */
  pos: [number, number, number];
  quat: [number, number, number, number];
}

export interface MotionJoint {
  name: string;
  kind: JointKind;
  /** Index into `MotionModel.bodies`. */
  body: number;
  /** First coordinate in a frame's `qpos`. */
  qposAdr: number;
  /** Anchor (jnt_pos) and axis (hinge, slide) in the body frame. */
  pos: [number, number, number];
  axis: [number, number, number];
}

/** A drawable geom as a triangle mesh in its body's frame, placed by `pos`/`quat`. */
export interface MotionGeom {
  name: string;
  body: number;
  pos: [number, number, number];
  quat: [number, number, number, number];
  /** sRGB colour and opacity, as MuJoCo gives it. */
  rgba: [number, number, number, number];
  positions: Float32Array;
  normals: Float32Array;
  indices: Uint32Array;
}

export interface MotionModel {
  character: string;
  /** The moving bodies, world excluded, in MuJoCo's order (a parent always before its children). */
  bodies: MotionBody[];
  joints: MotionJoint[];
  geoms: MotionGeom[];
}

/**
 * The joint coordinates per frame. The writers pose the bodies from them (pose.ts), rather than
 * from MjData's xpos/xquat, which after `mj_step` still hold the pose before the step's
 * integration: poses and joint angles then belong to one instant.
 */
export interface MotionFrames {
  /** Seconds between frames. */
  frameTime: number;
  /** Per frame: MuJoCo's qpos. */
  qpos: Float64Array[];
}

/** One recorded episode, as the writers take it. */
export interface Motion {
  model: MotionModel;
  frames: MotionFrames;
}

/** Reads the body tree, joints and drawable geoms of the Sim's model (world geoms such as the floor left out). */
export function describeModel(sim: Sim, character: string): MotionModel {
  const { mj, model } = sim;
  const bodies: MotionBody[] = [];
  // Model arrays are live views into the WebAssembly heap: read them here, keep nothing.
  const parent = model.body_parentid as Int32Array;
  const bodyPos = model.body_pos as Float64Array;
  const bodyQuat = model.body_quat as Float64Array;
  for (let b = 1; b < model.nbody; b++) {
    bodies.push({
      name: sim.nameOf('body', b) || `body${b}`,
      parent: parent[b] - 1,
      pos: triple(bodyPos, b),
      quat: quad(bodyQuat, b),
    });
  }

  const kinds = new Map<number, JointKind>([
    [mj.mjtJoint.mjJNT_FREE.value, 'free'],
    [mj.mjtJoint.mjJNT_BALL.value, 'ball'],
    [mj.mjtJoint.mjJNT_SLIDE.value, 'slide'],
    [mj.mjtJoint.mjJNT_HINGE.value, 'hinge'],
  ]);
  const jntType = model.jnt_type as Int32Array;
  const jntBody = model.jnt_bodyid as Int32Array;
  const jntAdr = model.jnt_qposadr as Int32Array;
  const jntAxis = model.jnt_axis as Float64Array;
  const jntPos = model.jnt_pos as Float64Array;
  const joints: MotionJoint[] = [];
  for (let j = 0; j < model.njnt; j++) {
    const kind = kinds.get(jntType[j]);
    if (!kind) throw new Error(`joint ${j} of ${character} has a type the export does not know (${jntType[j]})`);
    joints.push({ name: sim.nameOf('joint', j) || `joint${j}`, kind, body: jntBody[j] - 1, qposAdr: jntAdr[j], pos: triple(jntPos, j), axis: triple(jntAxis, j) });
  }

  const types = geomTypes(mj);
  const read = readGeoms(model);
  const { type, size, pos, quat, bodyId, rgba } = read;
  const geoms: MotionGeom[] = [];
  for (let g = 0; g < read.count; g++) {
    if (bodyId[g] === 0 || !isVisibleGeom(read, g)) continue;
    const colour = quad(rgba, g);
    const shape = shapeGeometry(types, type[g], triple(size, g));
    if (!shape) continue; // meshes, height fields: the characters have none
    const index = shape.getIndex();
    geoms.push({
      name: sim.nameOf('geom', g) || `geom${g}`,
      body: bodyId[g] - 1,
      pos: triple(pos, g),
      quat: quad(quat, g),
      rgba: colour,
      positions: Float32Array.from(shape.getAttribute('position').array),
      normals: Float32Array.from(shape.getAttribute('normal').array),
      indices: index ? Uint32Array.from(index.array) : Uint32Array.from({ length: shape.getAttribute('position').count }, (_, i) => i),
    });
    shape.dispose();
  }
  return { character, bodies, joints, geoms };
}

/**
 * Keeps the frames of the episode about to run on `sim`: the initial pose as frame 0, then every
 * `stride`-th physics step as `onStep` sees it. `fps` picks the stride: the whole number of
 * physics steps per frame nearest to it (at least 1), so every frame is a simulated state, never
 * an interpolation. Pass `onStep` to the runner's `run`, beside any other observer.
 */
export function motionRecorder(sim: Sim, fps = DEFAULT_MOTION_FPS): { frames: MotionFrames; onStep: (s: Sim) => void } {
  if (!(fps > 0)) throw new Error(`frames per second must be positive; got ${fps}`);
  const stride = Math.max(1, Math.round(1 / (fps * sim.timestep)));
  const frames: MotionFrames = { frameTime: stride * sim.timestep, qpos: [] };
  const keep = (s: Sim) => frames.qpos.push(s.views.qpos.slice());
  sim.reset(); // the state every episode starts from
  keep(sim);
  let step = 0;
  return {
    frames,
    onStep: (s) => {
      if (++step % stride === 0) keep(s);
    },
  };
}

/** Runs `genome`'s episode on the runner's Sim and keeps its frames (`motionRecorder`). */
export function recordMotion(runner: EpisodeRunner, genome: ArrayLike<number>, fps = DEFAULT_MOTION_FPS): MotionFrames {
  const { frames, onStep } = motionRecorder(runner.sim, fps);
  runner.run(genome, onStep);
  return frames;
}

/** Per-geom rgba, the material's where a geom has one (as MuJoCo draws it). */
function triple(a: ArrayLike<number>, i: number): [number, number, number] {
  return [a[3 * i], a[3 * i + 1], a[3 * i + 2]];
}

function quad(a: ArrayLike<number>, i: number): [number, number, number, number] {
  return [a[4 * i], a[4 * i + 1], a[4 * i + 2], a[4 * i + 3]];
}

/** `base`, or `base_2`, `base_3` … where it is taken; the name returned is taken from then on. */
export function uniqueName(base: string, taken: Set<string>): string {
  let name = base;
  for (let n = 2; taken.has(name); n++) name = `${base}_${n}`;
  taken.add(name);
  return name;
}
