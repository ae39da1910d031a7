/**
 * BVH (Biovision hierarchy) from a recorded motion: one joint per body of the character's
 * tree, one frame per recorded frame.
 *
 * Conventions, chosen to import into Blender as they are:
 * - y-up (MuJoCo's (x, y, z) written as (x, z, −y)), metres; Blender's default import
 *   (forward −Z, up Y) turns it back to z-up.
 * - The root has OFFSET 0 0 0 and six channels: its world position, then its rotation.
 * - Every other joint has OFFSET = its body_pos in the rest pose and three rotation channels,
 *   its rotation relative to its parent (body_quat included). A body whose offset changes (a
 *   slide joint, as the monoped's piston, or a hinge off the body's origin) also gets three
 *   position channels first, holding its whole translation in the parent's frame, as Blender
 *   reads them (three.js's BVHLoader adds the OFFSET to them).
 * - Rotations are "Zrotation Xrotation Yrotation" in degrees, R = Rz·Rx·Ry, everywhere. Each
 *   rotation has two such triples (z, x, y) and (z + 180, 180 − x, y + 180), and each angle may
 *   take whole turns: of these, a frame takes the one nearest the frame before (a turn past 180°
 *   reads 181°, not −179°), so that a tool that keys or resamples the curves as written does
 *   not spin the body between two frames.
 */
import { Euler, Quaternion } from 'three';
import { uniqueName, type MotionFrames, type MotionModel } from './motion.ts';
import { localPoses, rotationToYUp, toYUp, type Vec3 } from './pose.ts';

const ROTATION_CHANNELS = ['Zrotation', 'Xrotation', 'Yrotation'];
const POSITION_CHANNELS = ['Xposition', 'Yposition', 'Zposition'];
/** A leaf's End Site, when its geoms give no better point: this far along its parent's bone (m). */
const DEFAULT_END_LENGTH = 0.05;
const DIGITS = 6;

export function writeBvh(model: MotionModel, frames: MotionFrames): string {
  const roots = model.bodies.flatMap((b, i) => (b.parent < 0 ? [i] : []));
  if (roots.length !== 1) throw new Error(`a BVH holds one skeleton, but ${model.character} has ${roots.length} root bodies`);
  if (frames.qpos.length === 0) throw new Error('the motion has no frames');
  const children = model.bodies.map((_, b) => model.bodies.flatMap((c, i) => (c.parent === b ? [i] : [])));
  // Bodies whose offset from their parent changes: a slide, or a turn about an anchor off the body's origin.
  const sliding = new Set(model.joints.filter((j) => j.kind === 'slide' || (j.kind !== 'free' && Math.hypot(...j.pos) > 0)).map((j) => j.body));
  const names = uniqueNames(model.bodies.map((b) => b.name));

  const lines: string[] = ['HIERARCHY'];
  const order: { body: number; position: boolean }[] = [];
  const writeJoint = (b: number, depth: number): void => {
    const pad = '  '.repeat(depth);
    const isRoot = model.bodies[b].parent < 0;
    const position = isRoot || sliding.has(b);
    order.push({ body: b, position });
    lines.push(`${pad}${isRoot ? 'ROOT' : 'JOINT'} ${names[b]}`, `${pad}{`);
    lines.push(`${pad}  OFFSET ${vec(isRoot ? [0, 0, 0] : toYUp(model.bodies[b].pos))}`);
    const channels = [...(position ? POSITION_CHANNELS : []), ...ROTATION_CHANNELS];
    lines.push(`${pad}  CHANNELS ${channels.length} ${channels.join(' ')}`);
    if (children[b].length === 0) {
      lines.push(`${pad}  End Site`, `${pad}  {`, `${pad}    OFFSET ${vec(toYUp(endOffset(model, b)))}`, `${pad}  }`);
    }
    for (const c of children[b]) writeJoint(c, depth + 1);
    lines.push(`${pad}}`);
  };
  writeJoint(roots[0], 0);

  lines.push('MOTION', `Frames: ${frames.qpos.length}`, `Frame Time: ${frames.frameTime.toFixed(DIGITS)}`);
  const q = new Quaternion();
  const e = new Euler();
  const previous = new Float64Array(3 * order.length).fill(NaN);
  for (let f = 0; f < frames.qpos.length; f++) {
    const poses = localPoses(model, frames, f);
    const values: string[] = [];
    order.forEach(({ body, position }, j) => {
      const pose = poses[body];
      if (position) values.push(vec(toYUp(pose.pos)));
      const [w, x, y, z] = rotationToYUp(pose.quat);
      e.setFromQuaternion(q.set(x, y, z, w), 'ZXY');
      const angles = nearestAngles([degrees(e.z), degrees(e.x), degrees(e.y)], previous.subarray(3 * j, 3 * j + 3));
      previous.set(angles, 3 * j);
      values.push(vec(angles));
    });
    lines.push(values.join(' '));
  }
  return lines.join('\n') + '\n';
}

/** Of the ZXY triples of one rotation, the one nearest `before` (NaN: the first frame, taken as it is). */
function nearestAngles([z, x, y]: Vec3, before: ArrayLike<number>): Vec3 {
  if (Number.isNaN(before[0])) return [z, x, y];
  const near = (a: number, b: number) => a + 360 * Math.round((b - a) / 360);
  const candidates: Vec3[] = [
    [z, x, y],
    [z + 180, 180 - x, y + 180],
  ].map((c) => c.map((a, k) => near(a, before[k])) as Vec3);
  const gap = (c: Vec3) => Math.abs(c[0] - before[0]) + Math.abs(c[1] - before[1]) + Math.abs(c[2] - before[2]);
  return gap(candidates[1]) < gap(candidates[0]) ? candidates[1] : candidates[0];
}

/** Where a leaf body's bone ends: the middle of its geoms, else a little past its own origin. */
function endOffset(model: MotionModel, b: number): Vec3 {
  const geoms = model.geoms.filter((g) => g.body === b);
  const mid: Vec3 = [0, 0, 0];
  for (const g of geoms) for (let k = 0; k < 3; k++) mid[k] += g.pos[k] / geoms.length;
  if (Math.hypot(...mid) > 1e-6) return mid;
  const [x, y, z] = model.bodies[b].pos;
  const n = Math.hypot(x, y, z);
  return n > 1e-6 ? [(x / n) * DEFAULT_END_LENGTH, (y / n) * DEFAULT_END_LENGTH, (z / n) * DEFAULT_END_LENGTH] : [0, 0, -DEFAULT_END_LENGTH];
}

/** BVH names are single words and must differ; MuJoCo's may hold other characters. */
function uniqueNames(names: string[]): string[] {
  const taken = new Set<string>();
  return names.map((name) => uniqueName(name.replace(/[^A-Za-z0-9_.-]/g, '_') || 'body', taken));
}

function vec(v: readonly number[]): string {
  return v.map((x) => (Object.is(Math.round(x * 10 ** DIGITS), -0) ? 0 : x).toFixed(DIGITS)).join(' ');
}

function degrees(rad: number): number {
  return (rad * 180) / Math.PI;
}
