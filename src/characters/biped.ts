/**
 * The biped (paper §4.1): the monoped's head on a small pelvis and two humanlike legs with
 * 1-DOF hip, knee and ankle joints and plates as feet. Model: public/models/biped.xml.
 */
import type { CharacterSpec } from './types.ts';

export const biped: CharacterSpec = {
  id: 'biped',
  label: 'Biped',
  description: 'Two humanlike legs with hip, knee and ankle under a heavy head; sideways balance comes only from its feet.',
  modelFile: 'biped.xml',
  modelFingerprint: '3df2009c',
  // The same physics with its contacts as explicit pairs (session 33).
  equivalentFingerprints: ['e45157bb'],
  headBody: 'head',
  headVelocitySensor: 'head_vel',
  joints: [
    { sensor: 'q_hip_l', range: [-0.5, 1.2] },
    { sensor: 'q_knee_l', range: [-0.05, 1.8] },
    { sensor: 'q_ankle_l', range: [-0.7, 0.4] },
    { sensor: 'q_hip_r', range: [-0.5, 1.2] },
    { sensor: 'q_knee_r', range: [-0.05, 1.8] },
    { sensor: 'q_ankle_r', range: [-0.7, 0.4] },
  ],
  feet: [
    { name: 'foot_l', touchSensor: 'touch_foot_l', leg: ['hip_l', 'knee_l', 'ankle_l'] },
    { name: 'foot_r', touchSensor: 'touch_foot_r', leg: ['hip_r', 'knee_r', 'ankle_r'] },
  ],
  actuators: ['hip_l', 'knee_l', 'ankle_l', 'hip_r', 'knee_r', 'ankle_r'],
  // The two legs' joints turn about the same axis with the same signs (biped.xml), so an angle mirrors onto the other leg's unchanged.
  mirrorPairs: [
    ['hip_l', 'hip_r'],
    ['knee_l', 'knee_r'],
    ['ankle_l', 'ankle_r'],
  ],
  floorContactSensors: [
    'floor_pelvis',
    'floor_head',
    'floor_thigh_l',
    'floor_shank_l',
    'floor_thigh_r',
    'floor_shank_r',
  ],
  /** Head centre standing on straight legs, settled (m). */
  nominalHeadHeight: 1.134,
  /**
   * 53 % of standing: the pelvis is then below 0.39 m, lower than a deep squat (hips and knees
   * at their limits); a biped whose head gets there does not get up again.
   */
  fallHeight: 0.6,
  /** Random and bang-bang control stay below 27 rad/s; instabilities reach hundreds. */
  maxJointSpeed: 50,
  defaultPopulation: 100,
};
