/**
 * The monoped (paper §4.1): a heavy head on a leg that tilts in two directions (hip pitch and
 * roll) and a powerful piston with a rubber foot. Model: public/models/monoped.xml.
 */
import type { CharacterSpec } from './types.ts';

export const monoped: CharacterSpec = {
  id: 'monoped',
  label: 'Monoped',
  description: 'A heavy head on one leg that tilts two ways and a strong piston: it gets around by hopping.',
  modelFile: 'monoped.xml',
  modelFingerprint: '7c81adee',
  // The same physics with its contacts as explicit pairs (session 33).
  equivalentFingerprints: ['122bd584'],
  headBody: 'head',
  headVelocitySensor: 'head_vel',
  joints: [
    { sensor: 'q_hip_pitch', range: [-0.7, 0.7] },
    { sensor: 'q_hip_roll', range: [-0.5, 0.5] },
    { sensor: 'q_piston', range: [-0.12, 0.12] },
  ],
  feet: [{ name: 'foot', touchSensor: 'touch_foot', leg: ['hip_pitch', 'hip_roll', 'piston'] }],
  actuators: ['hip_pitch', 'hip_roll', 'piston'],
  floorContactSensors: ['floor_head', 'floor_leg', 'floor_piston'],
  /** Head centre standing on the disc foot with the piston at mid-stroke, settled (m). */
  nominalHeadHeight: 0.792,
  /**
   * 57 % of standing. Fully compressed (-0.12 m) and tilted to the hip limit (0.7 rad) the head
   * is still at about 0.52 m; below 0.45 m the leg leans more than 55° and cannot catch it.
   */
  fallHeight: 0.45,
  /** Random and bang-bang control stay below 20 rad/s and 10 m/s; instabilities reach hundreds. */
  maxJointSpeed: 50,
  defaultPopulation: 100,
};
