/**
 * Every character in the registry against its compiled MJCF, with the real MuJoCo module:
 * names, types and sizes of sensors and actuators, standing at rest, random control without
 * instabilities, a broken model's error, and freeing.
 */
import { afterEach, beforeAll, describe, expect, it } from 'vitest';
import { createCharacterSim, nodeCharacterSource, readModelXml } from '../../src/characters/model-xml-node.ts';
import { characterIds, characters, getCharacter, isCharacterId, isSameModel, modelChangeOf } from '../../src/characters/registry.ts';
import type { CharacterSpec } from '../../src/characters/types.ts';
import { footLabel } from '../../src/core/character.ts';
import { modelFingerprint, modelMismatch } from '../../src/core/model-fingerprint.ts';
import type { Sim } from '../../src/sim/sim.ts';
import { ModelError, loadMujoco, type Mujoco } from '../../wasm/mujoco.ts';
import { createRng } from '../../src/core/random.ts';
import { actuatorFeet } from '../../src/sim/sensors.ts';

/** Plausible limit on any body's linear speed (m/s): falls from these heights reach ~5. */
const MAX_BODY_SPEED = 20;
const G = 9.81;

let mj: Mujoco;
const live: Sim[] = [];

beforeAll(async () => {
  mj = await loadMujoco();
});

afterEach(() => {
  for (const sim of live.splice(0)) sim.dispose();
});

function open(spec: CharacterSpec, xml?: string): Sim {
  const sim = createCharacterSim(mj, spec, xml);
  live.push(sim);
  sim.reset();
  return sim;
}

function enumValue(group: unknown, key: string): number {
  const entry = (group as Record<string, { value: number } | undefined>)[key];
  if (!entry) throw new Error(`no MuJoCo enum value ${key}`);
  return entry.value;
}

/** The project's seeded generator, so every run sees the same control sequence. */
function prng(seed: number): () => number {
  const rng = createRng(seed);
  return () => rng.next();
}

/** Position-servo targets that hold every actuated joint at its initial (qpos0) angle. */
function initialTargets(sim: Sim): Float64Array {
  const m = sim.model;
  const trnid = m.actuator_trnid as Int32Array;
  const qposadr = m.jnt_qposadr as Int32Array;
  const qpos0 = m.qpos0 as Float64Array;
  const cr = m.actuator_ctrlrange as Float64Array;
  const out = new Float64Array(m.nu);
  for (let a = 0; a < m.nu; a++) {
    const q = qpos0[qposadr[trnid[2 * a]]];
    out[a] = Math.min(cr[2 * a + 1], Math.max(cr[2 * a], q));
  }
  return out;
}

interface RunStats {
  finite: boolean;
  maxBodySpeed: number;
  maxDofSpeed: number;
  /** Largest |qvel| over the last simulated second. */
  lastSecondMaxQvel: number;
  headHeight: number;
  /** Largest vertical displacement of any foot body during the first second (m). */
  firstSecondFootDrop: number;
}

/** Steps `seconds`, calling `control(step)` before each step, and watches the state. */
function run(sim: Sim, spec: CharacterSpec, seconds: number, control: (step: number) => void): RunStats {
  const m = sim.model;
  const v = sim.views;
  const dt = sim.timestep;
  const steps = Math.round(seconds / dt);
  const lastSecond = steps - Math.round(1 / dt);
  const head = sim.id('body', spec.headBody);
  const feet = spec.feet.map((f) => sim.id('body', f.name));
  const foot0 = feet.map((b) => v.xpos[3 * b + 2]);
  const prev = Float64Array.from(v.xpos);
  const stats: RunStats = { finite: true, maxBodySpeed: 0, maxDofSpeed: 0, lastSecondMaxQvel: 0, headHeight: 0, firstSecondFootDrop: 0 };
  for (let i = 0; i < steps; i++) {
    control(i);
    sim.step();
    for (let b = 1; b < m.nbody; b++) {
      const dx = v.xpos[3 * b] - prev[3 * b];
      const dy = v.xpos[3 * b + 1] - prev[3 * b + 1];
      const dz = v.xpos[3 * b + 2] - prev[3 * b + 2];
      const speed = Math.hypot(dx, dy, dz) / dt;
      if (!Number.isFinite(speed)) stats.finite = false;
      else if (speed > stats.maxBodySpeed) stats.maxBodySpeed = speed;
    }
    prev.set(v.xpos);
    for (let k = 0; k < m.nv; k++) {
      const q = Math.abs(v.qvel[k]);
      if (!Number.isFinite(q)) stats.finite = false;
      if (q > stats.maxDofSpeed) stats.maxDofSpeed = q;
      if (i >= lastSecond && q > stats.lastSecondMaxQvel) stats.lastSecondMaxQvel = q;
    }
    if (i * dt < 1) {
      feet.forEach((b, f) => {
        stats.firstSecondFootDrop = Math.max(stats.firstSecondFootDrop, foot0[f] - v.xpos[3 * b + 2]);
      });
    }
  }
  for (let k = 0; k < m.nq; k++) if (!Number.isFinite(v.qpos[k])) stats.finite = false;
  stats.headHeight = v.xpos[3 * head + 2];
  return stats;
}

function sensorReading(sim: Sim, name: string): number {
  const s = sim.id('sensor', name);
  return sim.views.sensordata[(sim.model.sensor_adr as Int32Array)[s]];
}

describe('registry', () => {
  it('lists the three characters under their own ids', () => {
    expect([...characterIds]).toEqual(['monoped', 'biped', 'quadruped']);
    for (const id of characterIds) {
      expect(characters[id].id).toBe(id);
      expect(getCharacter(id)).toBe(characters[id]);
      expect(characters[id].modelFile).toBe(`${id}.xml`);
    }
    expect(characters.monoped.defaultPopulation).toBe(100);
    expect(characters.biped.defaultPopulation).toBe(100);
    expect(characters.quadruped.defaultPopulation).toBe(250);
  });

  it("labels each character's feet by their bodies' names, shortly", () => {
    expect(characterIds.map((id) => characters[id].feet.map(footLabel))).toEqual([['foot'], ['l', 'r'], ['fl', 'fr', 'rl', 'rr']]);
  });

  it('rejects unknown ids, naming the valid ones', () => {
    expect(isCharacterId('biped')).toBe(true);
    expect(isCharacterId('hexapod')).toBe(false);
    expect(isCharacterId(3)).toBe(false);
    expect(isCharacterId('toString')).toBe(false);
    expect(() => getCharacter('hexapod')).toThrow(/hexapod.*monoped, biped, quadruped/);
    expect(() => nodeCharacterSource('hexapod')).toThrow(/valid ids/);
  });

  it("records each model's fingerprint, which a comment or an indentation does not change, and physics does", () => {
    for (const id of characterIds) {
      const xml = readModelXml(characters[id]); // throws if the spec's fingerprint is not the file's
      expect(characters[id].modelFingerprint, `${id}: src/characters/${id}.ts`).toBe(modelFingerprint(xml));
      expect(modelFingerprint(xml.replace(/\n/g, '\r\n  ').replace('<mujoco', '<!-- a new comment -->\n<mujoco'))).toBe(modelFingerprint(xml));
      expect(modelFingerprint(xml.replace(/mass="(\d)/, 'mass="1$1'))).not.toBe(modelFingerprint(xml));
    }
    // An edited model whose spec still records the old fingerprint is refused, naming the fix.
    expect(() => readModelXml({ ...characters.biped, modelFingerprint: '40f515be' })).toThrow(
      `public/models/biped.xml has changed: its fingerprint is ${characters.biped.modelFingerprint}, but the biped's spec records 40f515be. ` +
        `Links and run files carry it, so that a gait evolved on another version of the model says so: set modelFingerprint to '${characters.biped.modelFingerprint}' in src/characters/biped.ts.`,
    );
    // The biped before session 8 narrowed its hips from 0.2 to 0.14 m.
    expect(characters.biped.modelFingerprint).not.toBe('40f515be');
    expect(modelMismatch('biped', characters.biped.modelFingerprint, '40f515be')).toMatch(/^it was evolved on another version of the biped model \(fingerprint 40f515be; this evogait's is [0-9a-f]{8}\), so it may move differently/);
    expect(modelMismatch('biped', characters.biped.modelFingerprint, characters.biped.modelFingerprint)).toBeUndefined();
    expect(modelMismatch('biped', characters.biped.modelFingerprint, undefined)).toBeUndefined();
    // A version that steps the same (model-equivalence.test.ts) is no change; an older one is.
    const [equivalent] = characters.biped.equivalentFingerprints ?? [];
    expect(equivalent).toMatch(/^[0-9a-f]{8}$/);
    expect(modelChangeOf('biped', equivalent)).toBeUndefined();
    expect(isSameModel('biped', equivalent)).toBe(true);
    expect(modelChangeOf('biped', '40f515be')).toMatch(/fingerprint 40f515be/);
    expect(isSameModel('biped', '40f515be')).toBe(false);
    expect(isSameModel('biped', undefined)).toBe(false);
  });

  it('serves spec and MJCF by id for the evaluators', () => {
    const { spec, xml } = nodeCharacterSource('quadruped');
    expect(spec).toBe(characters.quadruped);
    expect(xml).toBe(readModelXml(spec));
    expect(xml).toContain('<mujoco model="quadruped">');
  });
});

describe.each(characterIds.map((id) => [id, characters[id]] as const))('%s', (_id, spec) => {
  it('matches its model: sensors, actuators, head, feet and floor contacts', () => {
    const sim = open(spec);
    const m = sim.model;
    const type = (s: number) => (m.sensor_type as Int32Array)[s];
    const dim = (s: number) => (m.sensor_dim as Int32Array)[s];
    const objtype = (s: number) => (m.sensor_objtype as Int32Array)[s];
    const objid = (s: number) => (m.sensor_objid as Int32Array)[s];
    const sens = mj.mjtSensor;
    const obj = mj.mjtObj;
    const siteBody = m.site_bodyid as Int32Array;

    // Conventions: a free-floating root, a plane called floor, gravity -z, implicitfast.
    expect((m.jnt_type as Int32Array)[0]).toBe(enumValue(mj.mjtJoint, 'mjJNT_FREE'));
    expect((m.body_parentid as Int32Array)[(m.jnt_bodyid as Int32Array)[0]]).toBe(0);
    const floor = sim.id('geom', 'floor');
    expect(floor).toBeGreaterThanOrEqual(0);
    expect((m.geom_type as Int32Array)[floor]).toBe(enumValue(mj.mjtGeom, 'mjGEOM_PLANE'));
    const opt = m.opt;
    try {
      expect(Array.from(opt.gravity as Float64Array)).toEqual([0, 0, -9.81]);
      expect(opt.integrator).toBe(enumValue(mj.mjtIntegrator, 'mjINT_IMPLICITFAST'));
    } finally {
      opt.delete();
    }

    // Head and its velocimeter.
    const head = sim.id('body', spec.headBody);
    expect(head).toBeGreaterThan(0);
    const hv = sim.id('sensor', spec.headVelocitySensor);
    expect(hv).toBeGreaterThanOrEqual(0);
    expect(type(hv)).toBe(enumValue(sens, 'mjSENS_VELOCIMETER'));
    expect(dim(hv)).toBe(3);
    expect(siteBody[objid(hv)]).toBe(head);

    // Joints and actuators: same count, same order, ctrlrange = joint range = spec range.
    expect(m.nu).toBe(spec.actuators.length);
    expect(spec.joints.length).toBe(spec.actuators.length);
    const trnid = m.actuator_trnid as Int32Array;
    const jntRange = m.jnt_range as Float64Array;
    const ctrlRange = m.actuator_ctrlrange as Float64Array;
    const forceRange = m.actuator_forcerange as Float64Array;
    spec.actuators.forEach((name, i) => {
      const a = sim.id('actuator', name);
      expect(a, name).toBe(i);
      expect((m.actuator_trntype as Int32Array)[a]).toBe(enumValue(mj.mjtTrn, 'mjTRN_JOINT'));
      // A position servo (gain kp, bias -kp q - kv qdot) with a force cap (autolimits: a
      // forcerange makes it force-limited; actuator_forcelimited itself has no JS binding).
      const gain = (m.actuator_gainprm as Float64Array)[10 * a];
      const bias = m.actuator_biasprm as Float64Array;
      expect((m.actuator_biastype as Int32Array)[a]).toBe(enumValue(mj.mjtBias, 'mjBIAS_AFFINE'));
      expect(gain).toBeGreaterThan(0);
      expect(bias[10 * a + 1]).toBe(-gain);
      expect(forceRange[2 * a]).toBeLessThan(0);
      expect(forceRange[2 * a + 1]).toBeGreaterThan(0);
      const joint = trnid[2 * a];
      expect(sim.nameOf('joint', joint)).toBe(name);

      const input = spec.joints[i];
      const s = sim.id('sensor', input.sensor);
      expect(s, input.sensor).toBeGreaterThanOrEqual(0);
      expect(input.sensor).toBe(`q_${name}`);
      expect(type(s)).toBe(enumValue(sens, 'mjSENS_JOINTPOS'));
      expect(dim(s)).toBe(1);
      expect(objtype(s)).toBe(enumValue(obj, 'mjOBJ_JOINT'));
      expect(objid(s)).toBe(joint);
      expect([jntRange[2 * joint], jntRange[2 * joint + 1]]).toEqual(input.range);
      expect([ctrlRange[2 * a], ctrlRange[2 * a + 1]]).toEqual(input.range);
      expect(input.range[0]).toBeLessThan(0); // the initial pose (0) lies inside the range
      expect(input.range[1]).toBeGreaterThan(0);
    });

    // Feet: a touch sensor on a site of that foot's body.
    const footBodies = new Set<number>();
    for (const foot of spec.feet) {
      const b = sim.id('body', foot.name);
      expect(b, foot.name).toBeGreaterThan(0);
      footBodies.add(b);
      const s = sim.id('sensor', foot.touchSensor);
      expect(s, foot.touchSensor).toBeGreaterThanOrEqual(0);
      expect(type(s)).toBe(enumValue(sens, 'mjSENS_TOUCH'));
      expect(dim(s)).toBe(1);
      expect(sim.nameOf('site', objid(s))).toBe(`${foot.name}_sole`);
      expect(siteBody[objid(s)]).toBe(b);
      // Its leg (the gated reflexes' switch): exactly the actuated joints on the chain from the root to the foot.
      const chain = new Set<number>();
      for (let body = b; body > 0; body = (m.body_parentid as Int32Array)[body]) chain.add(body);
      const onChain = spec.actuators.filter((_, a) => chain.has((m.jnt_bodyid as Int32Array)[trnid[2 * a]]));
      expect(foot.leg, foot.name).toEqual(onChain.filter((name) => name !== 'spine'));
    }
    expect(Array.from(actuatorFeet(spec)).filter((f) => f < 0).length).toBe(spec.actuators.includes('spine') ? 1 : 0);

    // One floor-contact sensor per body that is not a foot, against the floor geom.
    const covered = new Set<number>();
    for (const name of spec.floorContactSensors) {
      const s = sim.id('sensor', name);
      expect(s, name).toBeGreaterThanOrEqual(0);
      expect(type(s)).toBe(enumValue(sens, 'mjSENS_CONTACT'));
      expect(dim(s)).toBe(1);
      expect(objtype(s)).toBe(enumValue(obj, 'mjOBJ_BODY'));
      expect((m.sensor_reftype as Int32Array)[s]).toBe(enumValue(obj, 'mjOBJ_GEOM'));
      expect((m.sensor_refid as Int32Array)[s]).toBe(floor);
      expect(name).toBe(`floor_${sim.nameOf('body', objid(s))}`);
      expect(footBodies.has(objid(s))).toBe(false);
      covered.add(objid(s));
    }
    for (let b = 1; b < m.nbody; b++) {
      if (!footBodies.has(b)) expect(covered.has(b), `floor sensor for ${sim.nameOf('body', b)}`).toBe(true);
    }

    // Nothing else: the sensor inputs are exactly these.
    expect(m.nsensor).toBe(1 + spec.joints.length + spec.feet.length + spec.floorContactSensors.length);
    expect(m.nsensordata).toBe(3 + spec.joints.length + spec.feet.length + spec.floorContactSensors.length);

    // Plausible numbers.
    expect(spec.fallHeight).toBeGreaterThan(0.45 * spec.nominalHeadHeight);
    expect(spec.fallHeight).toBeLessThan(0.65 * spec.nominalHeadHeight);
    expect(spec.maxJointSpeed).toBeGreaterThanOrEqual(30);
    expect(spec.maxJointSpeed).toBeLessThanOrEqual(50);
  });

  it('holding its initial joint targets for 20 s, it stands still at its nominal head height', () => {
    const sim = open(spec);
    const targets = initialTargets(sim);
    const stats = run(sim, spec, 20, () => sim.views.ctrl.set(targets));
    expect(stats.finite).toBe(true);
    expect(sim.warnings()).toEqual({});
    expect(stats.firstSecondFootDrop).toBeLessThan(0.01); // placed just touching the floor
    expect(stats.maxBodySpeed).toBeLessThan(0.5);
    expect(stats.lastSecondMaxQvel).toBeLessThan(1e-2); // settled
    expect(stats.headHeight).toBeCloseTo(spec.nominalHeadHeight, 2);
    expect(stats.headHeight).toBeGreaterThan(spec.fallHeight);
    // The feet carry the whole weight; no other body touches the floor.
    const mass = (sim.model.body_mass as Float64Array).reduce((sum, x) => sum + x, 0);
    const touch = spec.feet.reduce((sum, f) => sum + sensorReading(sim, f.touchSensor), 0);
    expect(touch / (mass * G)).toBeCloseTo(1, 2);
    for (const name of spec.floorContactSensors) expect(sensorReading(sim, name), name).toBe(0);
  });

  it.each([1, 2])('under random bounded control (seed %i) for 20 s it stays physical', (seed) => {
    const sim = open(spec);
    const m = sim.model;
    const cr = m.actuator_ctrlrange as Float64Array;
    const next = prng(seed);
    const every = Math.round(0.1 / sim.timestep);
    let touchedFloor = false;
    const stats = run(sim, spec, 20, (step) => {
      if (step % every === 0) {
        for (let a = 0; a < m.nu; a++) sim.views.ctrl[a] = cr[2 * a] + next() * (cr[2 * a + 1] - cr[2 * a]);
      }
      if (!touchedFloor && step % 10 === 0) touchedFloor = spec.floorContactSensors.some((s) => sensorReading(sim, s) > 0);
    });
    expect(stats.finite).toBe(true);
    expect(sim.warnings()).toEqual({});
    expect(stats.maxBodySpeed).toBeLessThan(MAX_BODY_SPEED);
    expect(stats.maxDofSpeed).toBeLessThan(spec.maxJointSpeed);
    expect(sim.data.maxuse_arena).toBeGreaterThan(0);
    expect(sim.data.maxuse_arena).toBeLessThan(sim.data.narena / 4);
    expect(touchedFloor).toBe(true); // it fell, and the penalty sensors saw it
  });

  it('under bang-bang control switching every step it stays physical', () => {
    const sim = open(spec);
    const m = sim.model;
    const cr = m.actuator_ctrlrange as Float64Array;
    const next = prng(7);
    const stats = run(sim, spec, 10, () => {
      for (let a = 0; a < m.nu; a++) sim.views.ctrl[a] = cr[2 * a + (next() < 0.5 ? 0 : 1)];
    });
    expect(stats.finite).toBe(true);
    expect(sim.warnings()).toEqual({});
    expect(stats.maxBodySpeed).toBeLessThan(MAX_BODY_SPEED);
    expect(stats.maxDofSpeed).toBeLessThan(spec.maxJointSpeed);
    expect(sim.data.maxuse_arena).toBeLessThan(sim.data.narena / 4);
  });

  it('a broken MJCF raises an error naming the character and carrying MuJoCo’s message', () => {
    const broken = readModelXml(spec).replace('<actuator>', '<actuatr>');
    let error: unknown;
    try {
      open(spec, broken);
    } catch (err) {
      error = err;
    }
    expect(error).toBeInstanceOf(ModelError);
    const message = (error as Error).message;
    expect(message).toContain(`'${spec.id}'`);
    expect(message).toContain('MuJoCo Error');
    expect(message).toMatch(/actuatr/);
  });

  it('dispose() frees its handles, and a second call is harmless', () => {
    const sim = createCharacterSim(mj, spec);
    sim.reset();
    sim.step();
    sim.dispose();
    expect(sim.isDisposed).toBe(true);
    expect(() => sim.data.time).toThrow(/deleted/);
    expect(() => sim.model.nq).toThrow(/deleted/);
    expect(() => sim.dispose()).not.toThrow();
    expect(() => sim.reset()).toThrow(/disposed/);
  });
});
