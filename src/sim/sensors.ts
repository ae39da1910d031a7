/**
 * The network's inputs, read from a Sim by addresses resolved once per model (paper §4.1):
 * normalised joint angles, foot contact forces as fractions of the body weight, the head's
 * velocity in its own frame, and the gravity direction in the head frame; with
 * `controller.turnInput`, last, which way the command turns.
 */
import type { CharacterSpec } from '../core/character.ts';
import type { Command } from '../core/fitness.ts';
import type { IoMirror } from '../core/mirror.ts';
import type { CpgSize, NetworkShape } from '../core/network.ts';
import type { ControllerSettings } from '../core/settings.ts';
import type { Sim } from './sim.ts';

/** Standard gravity (m/s²), as in every model's <option gravity>. */
export const GRAVITY = 9.81;

export interface SensorMap {
  /** Number of network inputs. */
  inputs: number;
  /** Number of actuators (network outputs). */
  outputs: number;
  /** Σ body masses (kg). */
  totalMass: number;
  /** Body id of the head. */
  headBody: number;
  jointAdr: Int32Array;
  jointLo: Float64Array;
  jointHi: Float64Array;
  touchAdr: Int32Array;
  headVelAdr: number;
  floorContactAdr: Int32Array;
  /** qacc/qvel address of the joint each actuator drives. */
  actuatedDof: Int32Array;
  /** qpos address of the joint each actuator drives. */
  actuatedQpos: Int32Array;
  /** The foot (index into touchAdr) of each actuator's leg, −1 for an actuator of no leg. */
  actuatorFoot: Int32Array;
  /** qvel address of the root free joint's linear velocity (world frame), or -1 without one. */
  rootDof: number;
  ctrlLo: Float64Array;
  ctrlHi: Float64Array;
  /** Target of an output of 0: the joint's initial position, so a silent network stands. */
  ctrlMid: Float64Array;
  /** ctrlHi − ctrlMid and ctrlMid − ctrlLo: the spans an output of ±1 covers (computed once, not per step). */
  ctrlUp: Float64Array;
  ctrlDown: Float64Array;
  /** Names of the inputs, in order, for the network view and the reports. */
  inputNames: string[];
  /** Gain on the gravity direction's x and y in the head frame (settings.controller.tiltGain). */
  tiltGain: number;
  /** The turn input's value (`turnValue`), or NaN for a network without one. */
  turn: number;
}

/** The turn input for a command: +1 turn left, −1 turn right, 0 otherwise (the mirror's sign flips it). */
export function turnValue(command: Command): number {
  return command === 'left' ? 1 : command === 'right' ? -1 : 0;
}

/**
 * Resolves every name in `spec` against the model; throws naming what is missing. `turn`: the
 * value of a turn input (`turnValue`), or undefined for a network without one.
 */
export function mapSensors(sim: Sim, spec: CharacterSpec, tiltGain = 1, turn?: number): SensorMap {
  const model = sim.model;
  const sensorAdr = model.sensor_adr as Int32Array;
  const adrOf = (name: string): number => {
    const id = sim.id('sensor', name);
    if (id < 0) throw new Error(`${spec.id}: the model has no sensor '${name}'`);
    return sensorAdr[id];
  };
  const headBody = sim.id('body', spec.headBody);
  if (headBody < 0) throw new Error(`${spec.id}: the model has no body '${spec.headBody}'`);

  const trnid = model.actuator_trnid as Int32Array;
  const dofadr = model.jnt_dofadr as Int32Array;
  const ctrlrange = model.actuator_ctrlrange as Float64Array;
  const actuatedDof = new Int32Array(spec.actuators.length);
  const actuatedQpos = new Int32Array(spec.actuators.length);
  const ctrlLo = new Float64Array(spec.actuators.length);
  const ctrlHi = new Float64Array(spec.actuators.length);
  const ctrlMid = new Float64Array(spec.actuators.length);
  const qpos0 = model.qpos0 as Float64Array;
  const qposadr = model.jnt_qposadr as Int32Array;
  spec.actuators.forEach((name, k) => {
    const id = sim.id('actuator', name);
    if (id < 0) throw new Error(`${spec.id}: the model has no actuator '${name}'`);
    if (id !== k) throw new Error(`${spec.id}: actuator '${name}' is number ${id} in the model but ${k} in the character`);
    const joint = trnid[2 * id];
    actuatedDof[k] = dofadr[joint];
    actuatedQpos[k] = qposadr[joint];
    ctrlLo[k] = ctrlrange[2 * id];
    ctrlHi[k] = ctrlrange[2 * id + 1];
    ctrlMid[k] = Math.min(ctrlHi[k], Math.max(ctrlLo[k], qpos0[qposadr[joint]]));
  });

  const FREE_JOINT = 0; // mjJNT_FREE
  const jntType = model.jnt_type as Int32Array;
  const rootDof = model.njnt > 0 && jntType[0] === FREE_JOINT ? dofadr[0] : -1;

  let totalMass = 0;
  for (const m of model.body_mass as Float64Array) totalMass += m;

  const names = inputNames(spec, turn !== undefined);
  return {
    inputs: names.length,
    outputs: spec.actuators.length,
    totalMass,
    headBody,
    jointAdr: Int32Array.from(spec.joints, (j) => adrOf(j.sensor)),
    jointLo: Float64Array.from(spec.joints, (j) => j.range[0]),
    jointHi: Float64Array.from(spec.joints, (j) => j.range[1]),
    touchAdr: Int32Array.from(spec.feet, (f) => adrOf(f.touchSensor)),
    headVelAdr: adrOf(spec.headVelocitySensor),
    floorContactAdr: Int32Array.from(spec.floorContactSensors, adrOf),
    actuatedDof,
    actuatedQpos,
    actuatorFoot: actuatorFeet(spec),
    rootDof,
    ctrlLo,
    ctrlHi,
    ctrlMid,
    ctrlUp: ctrlHi.map((hi, k) => hi - ctrlMid[k]),
    ctrlDown: ctrlMid.map((mid, k) => mid - ctrlLo[k]),
    inputNames: names,
    tiltGain,
    turn: turn ?? NaN,
  };
}

/** The network inputs of a character, in order; known from its spec alone, without MuJoCo. */
export function inputNames(spec: CharacterSpec, turnInput = false): string[] {
  return [
    ...spec.joints.map((j) => `angle ${j.sensor.replace(/^q_/, '')}`),
    ...spec.feet.map((f) => `contact ${f.name}`),
    'head vx', 'head vy', 'head vz',
    'gravity x', 'gravity y', 'gravity z',
    ...(turnInput ? [TURN_INPUT] : []),
  ];
}

/** The turn input's name (`controller.turnInput`). */
export const TURN_INPUT = 'turn';

/** Where each group of a character's inputs begins (`inputNames`' order): its joint angles from 0, then the feet's contacts, the head's velocity, the gravity direction. */
export function inputOffsets(spec: CharacterSpec): { angles: 0; contacts: number; headVelocity: number; gravity: number } {
  const contacts = spec.joints.length;
  const headVelocity = contacts + spec.feet.length;
  return { angles: 0, contacts, headVelocity, gravity: headVelocity + 3 };
}

/**
 * How a character's inputs and outputs mirror left onto right (core/mirror.ts), from its
 * `mirrorPairs` and `mirrorMidline`; throws for a character without pairs (the monoped), or
 * whose pairs leave an actuator, a joint or a foot without its image.
 */
export function ioMirror(spec: CharacterSpec, turnInput = false): IoMirror {
  if (!spec.mirrorPairs?.length) throw new Error(`a mirrored controller needs a left and a right (the biped, the quadruped); the ${spec.id} has no left–right pairs of actuators`);
  const image = new Map<string, string>();
  for (const [a, b] of spec.mirrorPairs) {
    image.set(a, b);
    image.set(b, a);
  }
  for (const a of spec.mirrorMidline ?? []) {
    if (image.has(a)) throw new Error(`${spec.id}: actuator '${a}' is in a left–right pair and on the midline`);
    if (!spec.actuators.includes(a)) throw new Error(`${spec.id}: the midline names no actuator '${a}'`);
    image.set(a, a);
  }
  const outputPartner = spec.actuators.map((name) => {
    const k = spec.actuators.indexOf(image.get(name) ?? '');
    if (k < 0) throw new Error(`${spec.id}: actuator '${name}' has no mirror image`);
    return k;
  });
  const names = inputNames(spec, turnInput);
  const { contacts } = inputOffsets(spec);
  const inputPartner = names.map((name, k) => {
    if (k < contacts) {
      const actuator = spec.joints[k].sensor.replace(/^q_/, '');
      const j = spec.joints.findIndex((joint) => joint.sensor === `q_${image.get(actuator)}`);
      if (j < 0) throw new Error(`${spec.id}: the joint input '${name}' has no mirror image`);
      return j;
    }
    const f = k - contacts;
    if (f < spec.feet.length) {
      const leg = spec.feet[f].leg.map((a) => image.get(a));
      const other = spec.feet.findIndex((foot) => foot.leg.length === leg.length && foot.leg.every((a, i) => a === leg[i]));
      if (other < 0) throw new Error(`${spec.id}: the foot '${spec.feet[f].name}' has no mirror image`);
      return contacts + other;
    }
    return k; // the head's velocity, the gravity direction and the turn are their own images
  });
  // Sideways, and the way to turn: a left turn's mirror image turns right.
  const inputSign = names.map((name) => (name === 'head vy' || name === 'gravity y' || name === TURN_INPUT ? -1 : 1));
  return { inputPartner, inputSign, outputPartner };
}

/**
 * The joint-angle inputs of each left–right pair (`mirrorPairs`), left then right, for the
 * fitness's posture offset; empty for a character without pairs. `symmetry` > 0 (the weight
 * of that offset) with none is refused: the weight would do nothing.
 */
export function mirroredJointInputs(spec: CharacterSpec, symmetry = 0): Int32Array {
  const pairs = spec.mirrorPairs ?? [];
  if (symmetry > 0 && pairs.length === 0) throw new Error(`the symmetry weight scores left–right pairs of joints; the ${spec.id} has none (set symmetry to 0)`);
  const input = (actuator: string): number => {
    const j = spec.joints.findIndex((joint) => joint.sensor === `q_${actuator}`);
    if (j < 0) throw new Error(`${spec.id}: the mirrored actuator '${actuator}' has no joint input 'q_${actuator}'`);
    return j;
  };
  return Int32Array.from(pairs.flatMap(([left, right]) => [input(left), input(right)]));
}

/** The foot of each actuator's leg (−1: none); throws when a leg names an unknown actuator or one twice. */
export function actuatorFeet(spec: CharacterSpec): Int32Array {
  const feet = new Int32Array(spec.actuators.length).fill(-1);
  spec.feet.forEach((foot, f) => {
    for (const name of foot.leg) {
      const k = spec.actuators.indexOf(name);
      if (k < 0) throw new Error(`${spec.id}: the leg of '${foot.name}' names no actuator '${name}'`);
      if (feet[k] >= 0) throw new Error(`${spec.id}: actuator '${name}' is in two legs`);
      feet[k] = f;
    }
  });
  return feet;
}

/**
 * The controller's shape for a character, a CPG size, whether it has reflexes beside the CPG
 * and whether they are gated by foot contact (both only with a CPG).
 */
export function characterShape(spec: CharacterSpec, neurons: CpgSize, reflexes = false, reflexGate = false, turnInput = false): NetworkShape {
  const direct = reflexes && neurons > 0;
  return { inputs: inputNames(spec, turnInput).length, outputs: spec.actuators.length, neurons, ...(direct ? { reflexes: true } : {}), ...(direct && reflexGate ? { reflexGate: true } : {}) };
}

/** `characterShape` from a run's controller settings. */
export function controllerShape(spec: CharacterSpec, { neurons, reflexes, reflexGate, turnInput }: ControllerSettings): NetworkShape {
  return characterShape(spec, neurons, reflexes, reflexGate, turnInput);
}

/**
 * Sets each output's stance flag (1: its leg's foot bears more than `threshold` of the body
 * weight; an actuator of no leg: any foot does), for gated reflexes.
 */
export function writeStance(map: SensorMap, footForces: Float64Array, threshold: number, stance: Uint8Array): void {
  let any = 0;
  for (let f = 0; f < footForces.length; f++) if (footForces[f] > threshold) any = 1;
  for (let k = 0; k < map.outputs; k++) {
    const f = map.actuatorFoot[k];
    stance[k] = f < 0 ? any : footForces[f] > threshold ? 1 : 0;
  }
}

/** Fills `inputs` and `footForces` (fractions of body weight) from the current state. */
export function readInputs(sim: Sim, map: SensorMap, inputs: Float64Array, footForces: Float64Array): void {
  const { sensordata: sd, xquat } = sim.views;
  let k = 0;
  for (let j = 0; j < map.jointAdr.length; j++) {
    const lo = map.jointLo[j];
    const hi = map.jointHi[j];
    inputs[k++] = (2 * (sd[map.jointAdr[j]] - lo)) / (hi - lo) - 1;
  }
  const weight = map.totalMass * GRAVITY;
  for (let f = 0; f < map.touchAdr.length; f++) {
    const force = sd[map.touchAdr[f]] / weight;
    footForces[f] = force;
    // Clipped: a landing spikes to many body weights and would swamp the other inputs.
    inputs[k++] = force > 2 ? 2 : force;
  }
  const v = map.headVelAdr;
  inputs[k++] = sd[v];
  inputs[k++] = sd[v + 1];
  inputs[k++] = sd[v + 2];
  // Gravity (0, 0, −1) in the head frame is −(third row of the head's rotation matrix).
  const q = 4 * map.headBody;
  const w = xquat[q];
  const x = xquat[q + 1];
  const y = xquat[q + 2];
  const z = xquat[q + 3];
  // A gain of 1 multiplies by 1, exactly: the bits of the gaits evolved before the gain existed.
  const g = map.tiltGain;
  inputs[k++] = g * (-2 * (x * z - w * y));
  inputs[k++] = g * (-2 * (y * z + w * x));
  inputs[k++] = -(1 - 2 * (x * x + y * y));
  if (k < map.inputs) inputs[k] = map.turn;
}

/**
 * Writes the network's outputs in [−1, 1] as actuator targets: 0 is the initial pose, ±1 the
 * ends of the range. With `direction` (each target's latest direction of change, updated), it
 * returns how many targets reversed direction. (The ranges are not centred on the standing pose: a plain linear map
 * would send a silent network into a crouch.)
 */
export function writeControls(map: SensorMap, outputs: Float64Array, ctrl: Float64Array, direction?: Int8Array): number {
  let reversals = 0;
  for (let k = 0; k < map.outputs; k++) {
    const o = outputs[k];
    const mid = map.ctrlMid[k];
    const c = mid + o * (o >= 0 ? map.ctrlUp[k] : map.ctrlDown[k]);
    if (direction) {
      // Counted here, where the target is written: the vibration guard of the episode.
      const delta = c - ctrl[k];
      const d = delta > 1e-9 ? 1 : delta < -1e-9 ? -1 : 0;
      if (d !== 0) {
        if (direction[k] !== 0 && d !== direction[k]) reversals++;
        direction[k] = d;
      }
    }
    ctrl[k] = c;
  }
  return reversals;
}

/** Whether any non-foot body touches the floor now. */
export function floorContact(sim: Sim, map: SensorMap): boolean {
  const sd = sim.views.sensordata;
  for (let i = 0; i < map.floorContactAdr.length; i++) if (sd[map.floorContactAdr[i]] > 0) return true;
  return false;
}
