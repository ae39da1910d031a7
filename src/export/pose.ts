/**
 * Pose arithmetic shared by the motion writers: each body's pose relative to its parent, and
 * MuJoCo's z-up frame turned into the y-up frame of glTF and BVH.
 *
 * Y-up: MuJoCo's (x, y, z) becomes (x, z, −y), a quarter turn about x. Blender's importers
 * turn y-up files back to z-up the opposite way, so there the character walks along +x with
 * its head up, as in the app.
 */
import type { MotionFrames, MotionModel } from './motion.ts';

export type Vec3 = [number, number, number];
/** A quaternion as (w, x, y, z), MuJoCo's order. */
export type Quat = [number, number, number, number];

const HALF_SQRT2 = Math.SQRT1_2;
/** The quarter turn about x that takes z-up to y-up (w, x, y, z). */
export const Z_UP_TO_Y_UP: Quat = [HALF_SQRT2, -HALF_SQRT2, 0, 0];

/** A vector of MuJoCo's frame in the y-up frame. */
export function toYUp([x, y, z]: Vec3): Vec3 {
  return [x, z, -y];
}

/** A rotation of MuJoCo's frame in the y-up frame (the conjugate by the quarter turn). */
export function rotationToYUp(q: Quat): Quat {
  const [w, x, y, z] = q;
  return [w, x, z, -y];
}

export function multiply([aw, ax, ay, az]: Quat, [bw, bx, by, bz]: Quat): Quat {
  return [
    aw * bw - ax * bx - ay * by - az * bz,
    aw * bx + ax * bw + ay * bz - az * by,
    aw * by - ax * bz + ay * bw + az * bx,
    aw * bz + ax * by - ay * bx + az * bw,
  ];
}

export function conjugate([w, x, y, z]: Quat): Quat {
  return [w, -x, -y, -z];
}

export function normalise(q: Quat): Quat {
  const n = Math.hypot(q[0], q[1], q[2], q[3]);
  return [q[0] / n, q[1] / n, q[2] / n, q[3] / n];
}

/** `v` rotated by the unit quaternion `q`. */
export function rotate(q: Quat, [x, y, z]: Vec3): Vec3 {
  const [, rx, ry, rz] = multiply(multiply(q, [0, x, y, z]), conjugate(q));
  return [rx, ry, rz];
}

/** The rotation by `angle` (rad) about the unit `axis`. */
export function axisAngle([x, y, z]: Vec3, angle: number): Quat {
  const s = Math.sin(angle / 2);
  return [Math.cos(angle / 2), x * s, y * s, z * s];
}

/** Angle (rad) between two orientations, whatever the sign of either quaternion. */
export function angleBetween(a: Quat, b: Quat): number {
  // atan2 of the relative rotation, not acos of a dot product: acos loses precision near 0.
  const [w, x, y, z] = multiply(conjugate(a), b);
  return 2 * Math.atan2(Math.hypot(x, y, z), Math.abs(w));
}

export interface LocalPose {
  /** Translation in the parent's frame (the world's for a root). */
  pos: Vec3;
  /** Rotation relative to the parent, unit, (w, x, y, z). */
  quat: Quat;
}

/**
 * Every body's pose relative to its parent at frame `f`, from the joint coordinates as
 * MuJoCo's forward kinematics computes it: body_pos and body_quat, then each joint of the
 * body in order (a hinge or ball turns about its anchor, a slide moves along its axis, a free
 * joint sets the pose outright).
 */
export function localPoses(model: MotionModel, frames: MotionFrames, f: number): LocalPose[] {
  const qpos = frames.qpos[f];
  const poses: LocalPose[] = model.bodies.map((body) => ({ pos: [...body.pos], quat: [...body.quat] }));
  for (const j of model.joints) {
    const pose = poses[j.body];
    const q = qpos.subarray(j.qposAdr);
    if (j.kind === 'free') {
      pose.pos = [q[0], q[1], q[2]];
      pose.quat = normalise([q[3], q[4], q[5], q[6]]);
    } else if (j.kind === 'slide') {
      const a = rotate(pose.quat, j.axis);
      pose.pos = [pose.pos[0] + a[0] * q[0], pose.pos[1] + a[1] * q[0], pose.pos[2] + a[2] * q[0]];
    } else {
      // Turn about the anchor: it stays where it was.
      const anchor = add(pose.pos, rotate(pose.quat, j.pos));
      pose.quat = normalise(multiply(pose.quat, j.kind === 'hinge' ? axisAngle(j.axis, q[0]) : [q[0], q[1], q[2], q[3]]));
      const moved = rotate(pose.quat, j.pos);
      pose.pos = [anchor[0] - moved[0], anchor[1] - moved[1], anchor[2] - moved[2]];
    }
  }
  return poses;
}

function add(a: Vec3, b: Vec3): Vec3 {
  return [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
}

/** `q`, or its negation where that lies nearer `previous`: keyframes then interpolate the short way. */
export function sameHemisphere(q: Quat, previous: Quat | undefined): Quat {
  if (!previous) return q;
  const d = q[0] * previous[0] + q[1] * previous[1] + q[2] * previous[2] + q[3] * previous[3];
  return d < 0 ? [-q[0], -q[1], -q[2], -q[3]] : q;
}
