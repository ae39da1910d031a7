/**
 * The quadruped (paper §4.1): a two-segment body (chest and rear joined by an actuated spine
 * hinge) with a head, four legs with 2-DOF hips (pitch, roll) and 1-DOF knees.
 * Model: public/models/quadruped.xml.
 */
import type { CharacterSpec } from './types.ts';

const legs = ['fl', 'fr', 'rl', 'rr'] as const;
const legJoints = ['hip_pitch', 'hip_roll', 'knee'] as const;
const ranges: Record<(typeof legJoints)[number], [number, number]> = {
  hip_pitch: [-0.8, 0.8],
  hip_roll: [-0.25, 0.5],
  knee: [-0.05, 1.8],
};
const jointNames = [...legs.flatMap((leg) => legJoints.map((j) => `${leg}_${j}`)), 'spine'];
const jointRange = (name: string): [number, number] =>
  name === 'spine' ? [-0.35, 0.35] : [...ranges[name.slice(3) as (typeof legJoints)[number]]];

export const quadruped: CharacterSpec = {
  id: 'quadruped',
  label: 'Quadruped',
  description: 'A dog-sized body in two segments with a flexible spine, a head and four legs: it can walk, trot or bound.',
  modelFile: 'quadruped.xml',
  modelFingerprint: 'ae349788',
  // The same physics with its contacts as explicit pairs (session 33).
  equivalentFingerprints: ['7d05748e'],
  headBody: 'head',
  headVelocitySensor: 'head_vel',
  joints: jointNames.map((name) => ({ sensor: `q_${name}`, range: jointRange(name) })),
  feet: legs.map((leg) => ({ name: `${leg}_foot`, touchSensor: `touch_${leg}_foot`, leg: legJoints.map((j) => `${leg}_${j}`) })),
  actuators: jointNames,
  // quadruped.xml mirrors each right leg's joints onto the left's: the pitch hinges and the
  // knees turn about ±y on both sides, the hip rolls about +x on the left and −x on the right,
  // so an angle mirrors onto the other leg's unchanged; the spine pitches, its own image
  // (tests/sim/mirror-physics.test.ts steps a mirrored state beside the state).
  mirrorPairs: (['fl', 'rl'] as const).flatMap((left) => legJoints.map((j) => [`${left}_${j}`, `${left[0]}r_${j}`] as const)),
  mirrorMidline: ['spine'],
  floorContactSensors: [
    'floor_chest',
    'floor_head',
    'floor_rear',
    ...legs.flatMap((leg) => [`floor_${leg}_thigh`, `floor_${leg}_shank`]),
  ],
  /** Head centre standing on straight legs, settled (m). */
  nominalHeadHeight: 0.649,
  /**
   * 54 % of standing: the chest is then about 0.23 m up, under half its standing height, far
   * lower than a crouch on bent legs; lying down puts the head near 0.1-0.2 m.
   */
  fallHeight: 0.35,
  /** Random and bang-bang control stay below 28 rad/s; instabilities reach hundreds. */
  maxJointSpeed: 50,
  defaultPopulation: 250,
};
