/**
 * Motion export round trips, with the real MuJoCo: a replay of a genome written as glTF and as
 * BVH, read back (glTF Transform's reader; three.js's BVHLoader, as an importer would), and
 * compared at every frame with joint coordinates recorded from an independent run of the same
 * episode. The expected poses are built from qpos and the joint axes, not from the body poses
 * the writers read, so a writer that mixed up frames, axes or orders would fail.
 */
import { readFileSync } from 'node:fs';
import { WebIO, type Document } from '@gltf-transform/core';
import validator from 'gltf-validator';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { afterEach, describe, expect, it } from 'vitest';
import { createCharacterSim } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { centerCrossingGenome } from '../../src/core/init.ts';
import { createRng } from '../../src/core/random.ts';
import type { Settings } from '../../src/core/settings.ts';
import { writeBvh } from '../../src/export/bvh.ts';
import { motionFormatOf } from '../../src/export/format.ts';
import { CLIP_NAME, writeGlb } from '../../src/export/gltf.ts';
import { describeModel, recordMotion, type MotionFrames, type MotionModel } from '../../src/export/motion.ts';
import { Z_UP_TO_Y_UP, angleBetween, multiply, rotate, type Quat, type Vec3 } from '../../src/export/pose.ts';
import { EpisodeRunner } from '../../src/sim/episode.ts';
import { characterShape } from '../../src/sim/sensors.ts';
import { Sim } from '../../src/sim/sim.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { testSettings } from '../fixtures/settings.ts';

/** BVH keeps 6 decimals (degrees, metres); glTF keeps float32. */
const ANGLE_TOLERANCE = 1e-5; // rad
const POSITION_TOLERANCE = 1e-5; // m

const sims: Sim[] = [];
afterEach(() => {
  for (const s of sims.splice(0)) s.dispose();
});

interface Case {
  name: string;
  settings: Settings;
  genome: Float32Array;
}

function fixtureCase(): Case {
  const run = JSON.parse(readFileSync(new URL('../fixtures/run-monoped.json', import.meta.url), 'utf8'));
  return { name: 'the monoped fixture run', settings: run.settings, genome: Float32Array.from(run.best.genome) };
}

function centerCrossingCase(character: string): Case {
  const settings = testSettings(character, { seconds: 1 });
  const shape = characterShape(getCharacter(character), settings.controller.neurons);
  return { name: `a center-crossing ${character}`, settings, genome: centerCrossingGenome(shape, createRng(3), { targetPeriod: settings.controller.cpgPeriod }) };
}

/** A fresh Sim and runner, and the episode's qpos after the reset and after every step (the reference). */
async function replayOf({ settings, genome }: Case) {
  const spec = getCharacter(settings.character);
  const sim = createCharacterSim(await loadMujoco(), spec);
  sims.push(sim);
  const runner = new EpisodeRunner(sim, spec, settings);
  sim.reset();
  const qpos = [sim.views.qpos.slice()];
  runner.run(genome, (s) => qpos.push(s.views.qpos.slice()));
  return { sim, runner, qpos };
}

interface WorldPose {
  pos: Vec3;
  quat: Quat;
}

/** MuJoCo's own forward kinematics of `qpos`, on the test's Sim: world pose per body, world excluded. */
function mujocoPoses(sim: Sim, qpos: Float64Array): WorldPose[] {
  sim.views.qpos.set(qpos);
  sim.forward();
  const { xpos, xquat } = sim.views;
  return Array.from({ length: sim.model.nbody - 1 }, (_, i) => ({
    pos: [xpos[3 * i + 3], xpos[3 * i + 4], xpos[3 * i + 5]],
    quat: [xquat[4 * i + 4], xquat[4 * i + 5], xquat[4 * i + 6], xquat[4 * i + 7]],
  }));
}

/** World poses from the file's parent-relative ones (parents come first). */
function compose(model: MotionModel, local: WorldPose[]): WorldPose[] {
  const world: WorldPose[] = [];
  model.bodies.forEach((body, b) => {
    if (body.parent < 0) {
      world.push(local[b]);
      return;
    }
    const p = world[body.parent];
    const t = rotate(p.quat, local[b].pos);
    world.push({ pos: [p.pos[0] + t[0], p.pos[1] + t[1], p.pos[2] + t[2]], quat: multiply(p.quat, local[b].quat) });
  });
  return world;
}

/** Checks a frame read back against MuJoCo, and each lone hinge's angle against qpos. */
function expectFrame(model: MotionModel, sim: Sim, qpos: Float64Array, local: WorldPose[], what: string): void {
  const expected = mujocoPoses(sim, qpos);
  const read = compose(model, local);
  model.bodies.forEach((body, b) => {
    expect(distance(read[b].pos, expected[b].pos), `${body.name} position, ${what}`).toBeLessThan(POSITION_TOLERANCE);
    expect(angleBetween(read[b].quat, expected[b].quat), `${body.name} orientation, ${what}`).toBeLessThan(ANGLE_TOLERANCE);
    const joints = model.joints.filter((j) => j.body === b);
    if (joints.length === 1 && joints[0].kind === 'hinge' && angleBetween(body.quat, [1, 0, 0, 0]) === 0) {
      // The turn relative to the parent is the joint angle about its axis.
      const [w, x, y, z] = local[b].quat;
      const [ax, ay, az] = joints[0].axis;
      const angle = 2 * Math.atan2(x * ax + y * ay + z * az, w);
      expect(Math.abs(remainder(angle - qpos[joints[0].qposAdr])), `${joints[0].name} angle, ${what}`).toBeLessThan(ANGLE_TOLERANCE);
    }
  });
}

function remainder(a: number): number {
  return a - 2 * Math.PI * Math.round(a / (2 * Math.PI));
}

function distance(a: ArrayLike<number>, b: ArrayLike<number>): number {
  return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/** The y-up vector and rotation of the BVH back in MuJoCo's z-up frame. */
const fromYUp = (v: ArrayLike<number>): Vec3 => [v[0], -v[2], v[1]];
const quatFromYUpXyzw = (q: ArrayLike<number>): Quat => [q[3], q[0], -q[2], q[1]];

function channelArrays(doc: Document, node: string, path: 'translation' | 'rotation'): Float32Array {
  const animation = doc.getRoot().listAnimations().find((a) => a.getName() === CLIP_NAME)!;
  const channel = animation.listChannels().find((c) => c.getTargetNode()?.getName() === node && c.getTargetPath() === path);
  if (!channel) throw new Error(`no ${path} channel for ${node}`);
  expect(channel.getSampler()!.getInterpolation()).toBe('LINEAR');
  return channel.getSampler()!.getOutput()!.getArray() as Float32Array;
}

const cases = [fixtureCase(), centerCrossingCase('biped'), centerCrossingCase('quadruped')];

/** Writes a glTF, validates it and checks every frame read back against MuJoCo at `reference[f]`. */
async function checkGlb(model: MotionModel, frames: MotionFrames, sim: Sim, reference: Float64Array[]): Promise<void> {
  const glb = await writeGlb(model, frames);
  const report = await validator.validateBytes(glb);
  expect(report.issues.numErrors, JSON.stringify(report.issues.messages.slice(0, 5))).toBe(0);
  expect(report.issues.numWarnings, JSON.stringify(report.issues.messages.slice(0, 5))).toBe(0);
  expect(report.info.animationCount).toBe(1);
  expect(report.info.drawCallCount).toBe(model.geoms.length);

  const doc = await new WebIO().readBinary(glb);
  const root = doc.getRoot();
  const top = root.getDefaultScene()!.listChildren()[0];
  expect(angleBetween(quatFromXyzw(top.getRotation()), Z_UP_TO_Y_UP)).toBeLessThan(1e-7);
  expect(root.listMeshes()).toHaveLength(model.geoms.length);
  const names = root.listNodes().map((n) => n.getName());
  expect(new Set(names).size, 'every node has a name of its own').toBe(names.length);
  const times = root.listAnimations()[0].listSamplers()[0].getInput()!.getArray()!;
  expect(times).toHaveLength(frames.qpos.length);
  expect(times[times.length - 1]).toBeCloseTo((frames.qpos.length - 1) * frames.frameTime, 5);

  const translations: Float32Array[] = [];
  const rotations: Float32Array[] = [];
  for (const body of model.bodies) {
    // The node tree is the body tree.
    const node = root.listNodes().find((n) => n.getName() === body.name)!;
    expect(node.getParentNode()!.getName()).toBe(body.parent < 0 ? model.character : model.bodies[body.parent].name);
    translations.push(channelArrays(doc, body.name, 'translation'));
    rotations.push(channelArrays(doc, body.name, 'rotation'));
  }
  for (let f = 0; f < frames.qpos.length; f++) {
    const local = model.bodies.map((_, b) => ({ pos: vec3(translations[b].subarray(3 * f)), quat: quatFromXyzw(rotations[b].subarray(4 * f)) }));
    expectFrame(model, sim, reference[f], local, `glTF frame ${f}`);
  }
}

/** Writes a BVH, imports it with three.js and checks every frame against MuJoCo at `reference[f]`. */
function checkBvh(model: MotionModel, frames: MotionFrames, sim: Sim, reference: Float64Array[]): string {
  const text = writeBvh(model, frames);
  expect(text.startsWith('HIERARCHY\nROOT ')).toBe(true);
  expect(text).toContain(`Frames: ${frames.qpos.length}\nFrame Time: ${frames.frameTime.toFixed(6)}\n`);

  const { skeleton, clip } = new BVHLoader().parse(text);
  expect(skeleton.bones.map((bone) => bone.name)).toEqual(expect.arrayContaining(model.bodies.map((b) => b.name)));
  // Which joints the file gives position channels, from its own header.
  const positioned = new Set([...text.matchAll(/(?:ROOT|JOINT) (\S+)\s*\{\s*OFFSET [^\n]*\n\s*CHANNELS \d+ Xposition/g)].map((m) => m[1]));
  expect(positioned.has(model.bodies.find((b) => b.parent < 0)!.name)).toBe(true);
  const track = (name: string) => clip.tracks.find((t) => t.name === name)!.values;
  const offsets: Vec3[] = [];
  for (const body of model.bodies) {
    const bone = skeleton.getBoneByName(body.name)!;
    expect(bone.parent?.name ?? '', body.name).toBe(body.parent < 0 ? '' : model.bodies[body.parent].name);
    expect(track(`${body.name}.position`).length / 3).toBe(frames.qpos.length);
    // three.js adds the OFFSET to position channels; Blender, whose reading the file follows, does not.
    offsets.push(positioned.has(body.name) && body.parent >= 0 ? [bone.position.x, bone.position.y, bone.position.z] : [0, 0, 0]);
  }
  for (let f = 0; f < frames.qpos.length; f++) {
    const local = model.bodies.map((body, b) => {
      const p = track(`${body.name}.position`).subarray(3 * f, 3 * f + 3);
      const o = offsets[b];
      return { pos: fromYUp([p[0] - o[0], p[1] - o[1], p[2] - o[2]]), quat: quatFromYUpXyzw(track(`${body.name}.quaternion`).subarray(4 * f, 4 * f + 4)) };
    });
    expectFrame(model, sim, reference[f], local, `BVH frame ${f}`);
  }
  return text;
}

describe.each(cases)('motion export of $name', (c) => {
  it('writes a glTF that passes the Khronos validator and reads back with the replay’s poses', async () => {
    const { sim, runner, qpos } = await replayOf(c);
    const model = describeModel(sim, c.settings.character);
    const frames = recordMotion(runner, c.genome, 50);
    const stride = Math.round(frames.frameTime / sim.timestep);
    expect(frames.qpos.length).toBe(Math.floor((qpos.length - 1) / stride) + 1);
    await checkGlb(model, frames, sim, frames.qpos.map((_, f) => qpos[f * stride]));
  });

  it('writes a BVH that three.js imports with the replay’s root positions and joint angles', async () => {
    const { sim, runner, qpos } = await replayOf(c);
    const model = describeModel(sim, c.settings.character);
    const frames = recordMotion(runner, c.genome);
    const stride = Math.round(frames.frameTime / sim.timestep);
    checkBvh(model, frames, sim, frames.qpos.map((_, f) => qpos[f * stride]));
  });
});

/** Joints the characters lack: a hinge off the body's origin, a ball, a tilted body_quat, a slide below it. */
const JOINTS_XML = `<mujoco model="joints">
  <option timestep="0.005"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="base" pos="0 0 1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.05"/>
      <body name="arm" pos="0.1 0 0" euler="0.3 0 0.5">
        <joint name="offset_hinge" type="hinge" pos="0.05 0.02 0" axis="0 1 1"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03"/>
        <body name="wrist" pos="0.3 0 0">
          <joint name="ball" type="ball" pos="0 0.01 0"/>
          <geom type="sphere" size="0.04" pos="0.05 0 0"/>
          <body name="finger" pos="0.1 0 0" quat="0.9 0.1 0.3 0.2">
            <joint name="slide" type="slide" axis="1 0 1"/>
            <geom type="cylinder" size="0.02 0.03"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>`;

describe('motion export of other joints', () => {
  it('poses off-centre hinges, balls and slides under tilted bodies as MuJoCo does, in both formats', async () => {
    const sim = Sim.fromXml(await loadMujoco(), JOINTS_XML, 'joints');
    sims.push(sim);
    const model = describeModel(sim, 'joints');
    expect(model.joints.map((j) => j.kind)).toEqual(['free', 'hinge', 'ball', 'slide']);
    sim.reset();
    sim.views.qvel.set([0.3, -0.2, 0.5, 1, -2, 0.5, 4, 3, -5, 2, 1.5]); // spin, swing and slide as it falls
    const frames: MotionFrames = { frameTime: 5 * sim.timestep, qpos: [] };
    for (let step = 0; step <= 100; step++) {
      if (step % 5 === 0) frames.qpos.push(sim.views.qpos.slice());
      sim.step();
    }
    const reference = frames.qpos.map((q) => q.slice());
    await checkGlb(model, frames, sim, reference);
    checkBvh(model, frames, sim, reference);
  });

  it('carries BVH angles on by whole turns: a body spinning past 180° does not jump back by 360°', async () => {
    const sim = Sim.fromXml(await loadMujoco(), JOINTS_XML, 'joints');
    sims.push(sim);
    const model = describeModel(sim, 'joints');
    sim.reset();
    sim.views.qvel.set([0, 0, 0, 0, 0, 20]); // 20 rad/s about its own vertical axis: 29° a frame
    const frames: MotionFrames = { frameTime: 5 * sim.timestep, qpos: [] };
    for (let step = 0; step <= 100; step++) {
      if (step % 5 === 0) frames.qpos.push(sim.views.qpos.slice());
      sim.step();
    }
    const rows = writeBvh(model, frames).split('MOTION\n')[1].trim().split('\n').slice(2).map((r) => r.split(' ').map(Number));
    const rootRotation = rows.map((r) => r.slice(3, 6));
    const turned = Math.max(...rootRotation.map((r) => Math.max(...r.map(Math.abs))));
    expect(turned, 'the spin went past a half turn').toBeGreaterThan(180);
    // The root turns 29° a frame (its limbs swing freely, some faster): no jump of a whole turn.
    for (let f = 1; f < rows.length; f++) {
      for (let k = 0; k < 3; k++) expect(Math.abs(rootRotation[f][k] - rootRotation[f - 1][k]), `frame ${f}, root channel ${k}`).toBeLessThan(45);
    }
    checkBvh(model, frames, sim, frames.qpos.map((q) => q.slice()));
  });
});

describe('motion export', () => {
  it('moves the character: the root travels and a hinge turns over the recording', async () => {
    const c = cases[1];
    const { sim, runner } = await replayOf(c);
    const model = describeModel(sim, c.settings.character);
    const frames = recordMotion(runner, c.genome);
    const last = frames.qpos.length - 1;
    expect(distance(frames.qpos[0], frames.qpos[last])).toBeGreaterThan(0.01); // the free joint's position comes first
    const hinge = model.joints.find((j) => j.kind === 'hinge')!;
    const angles = frames.qpos.map((q) => q[hinge.qposAdr]);
    expect(Math.max(...angles) - Math.min(...angles)).toBeGreaterThan(0.05);
  });

  it('takes the format from the extension and refuses others with a reason', () => {
    expect(motionFormatOf('walk.GLB')).toEqual({ ok: true, value: 'glb' });
    expect(motionFormatOf('dir.v2/walk.bvh')).toEqual({ ok: true, value: 'bvh' });
    expect(motionFormatOf('walk.fbx')).toEqual({ ok: false, error: 'cannot export motion as .fbx: give a file ending in .glb or .bvh' });
    expect(motionFormatOf('walk.glb ')).toEqual({ ok: false, error: 'cannot export motion as ".glb ": give a file ending in .glb or .bvh' });
    expect(motionFormatOf('dir.v2/walk')).toMatchObject({ ok: false, error: expect.stringMatching(/has no extension/) });
  });

  it('refuses a frame rate that is not positive', async () => {
    const c = cases[0];
    const { runner } = await replayOf(c);
    expect(() => recordMotion(runner, c.genome, 0)).toThrow('frames per second must be positive; got 0');
  });
});

function vec3(a: ArrayLike<number>): Vec3 {
  return [a[0], a[1], a[2]];
}

function quatFromXyzw(q: ArrayLike<number>): Quat {
  return [q[3], q[0], q[1], q[2]];
}
