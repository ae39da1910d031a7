/**
 * The mirror of a controller (core/mirror.ts) is right only if the body is mirror-symmetric the
 * way `ioMirror` says: these tests put each character with a left and a right in a state and its
 * mirror image across the sagittal plane (y → −y), step both with mirrored controls, and check
 * that every network input stays the image `ioMirror` names, the sideways ones negated.
 */
import { afterEach, describe, expect, it } from 'vitest';
import { createCharacterSim } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import type { CharacterId } from '../../src/characters/types.ts';
import { createRng } from '../../src/core/random.ts';
import { ioMirror, mapSensors, readInputs } from '../../src/sim/sensors.ts';
import type { Sim } from '../../src/sim/sim.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';

const sims: Sim[] = [];
afterEach(() => {
  for (const s of sims.splice(0)) s.dispose();
});

/**
 * The mirror image of the free root's state: a position's y and a linear velocity's y negate; an
 * orientation and an angular velocity (axial vectors, in the body's frame for MuJoCo's free
 * joint) keep their y part and negate the others.
 */
function mirrorRoot(qpos: Float64Array, qvel: Float64Array): void {
  qpos[1] = -qpos[1];
  qpos[4] = -qpos[4];
  qpos[6] = -qpos[6];
  qvel[1] = -qvel[1];
  qvel[3] = -qvel[3];
  qvel[5] = -qvel[5];
}

describe.each<CharacterId>(['biped', 'quadruped'])('the %s mirrored across its sagittal plane', (id) => {
  it('reads the mirrored inputs in the mirrored state, and stays the mirror image of the state when stepped with mirrored controls', async () => {
    const mj = await loadMujoco();
    const spec = getCharacter(id);
    const [a, b] = [createCharacterSim(mj, spec), createCharacterSim(mj, spec)];
    sims.push(a, b);
    const map = mapSensors(a, spec);
    const io = ioMirror(spec);
    const rng = createRng(11);
    // A disturbed, moving start: every actuated joint off its pose, the root tilted, shifted and pushed.
    a.reset();
    const { qpos, qvel } = a.views;
    for (let k = 0; k < map.outputs; k++) {
      qpos[map.actuatedQpos[k]] += 0.15 * (map.ctrlHi[k] - map.ctrlLo[k]) * rng.uniform(-1, 1);
      qvel[map.actuatedDof[k]] = rng.uniform(-1, 1);
    }
    qpos[1] = 0.3;
    qpos[4] = 0.02;
    qpos[5] = -0.03;
    qpos[6] = 0.05;
    const norm = Math.hypot(qpos[3], qpos[4], qpos[5], qpos[6]);
    for (let i = 3; i < 7; i++) qpos[i] /= norm;
    for (let i = 0; i < 6; i++) qvel[i] = rng.uniform(-0.3, 0.3);
    // The image: each joint takes its image's angle and speed, the root is reflected.
    b.reset();
    b.views.qpos.set(qpos);
    b.views.qvel.set(qvel);
    for (let k = 0; k < map.outputs; k++) {
      const image = io.outputPartner[k];
      b.views.qpos[map.actuatedQpos[image]] = qpos[map.actuatedQpos[k]];
      b.views.qvel[map.actuatedDof[image]] = qvel[map.actuatedDof[k]];
    }
    mirrorRoot(b.views.qpos, b.views.qvel);
    a.forward();
    b.forward();

    const inputsA = new Float64Array(map.inputs);
    const inputsB = new Float64Array(map.inputs);
    const feet = new Float64Array(map.touchAdr.length);
    let worst = 0;
    const compare = () => {
      readInputs(a, map, inputsA, feet);
      readInputs(b, map, inputsB, feet);
      for (let k = 0; k < map.inputs; k++) worst = Math.max(worst, Math.abs(inputsB[k] - io.inputSign[k] * inputsA[io.inputPartner[k]]));
    };
    compare();
    expect(worst).toBeLessThan(1e-9);
    // A stride's worth of mirrored controls: each leg swings at its own phase.
    let touched = 0;
    for (let t = 0; t < 400; t++) {
      for (let k = 0; k < map.outputs; k++) {
        const c = map.ctrlMid[k] + 0.5 * (map.ctrlHi[k] - map.ctrlMid[k]) * Math.sin(2 * Math.PI * (t * a.timestep * 1.5 + k / map.outputs));
        a.views.ctrl[k] = c;
        b.views.ctrl[io.outputPartner[k]] = c;
      }
      a.step();
      b.step();
      compare();
      touched += feet.some((f) => f > 0.05) ? 1 : 0;
    }
    expect(touched).toBeGreaterThan(50); // the feet met the floor: the contacts are mirrored too
    expect(worst).toBeLessThan(1e-9); // 3e-12 seen over these 4 s
    // A mirror that pairs the wrong joints, or keeps a sideways sign, fails by far.
    const wrong = { ...io, inputSign: Array.from(io.inputSign, () => 1) };
    const image = wrong.inputSign.map((s, k) => s * inputsA[io.inputPartner[k]]);
    expect(Math.max(...image.map((v, k) => Math.abs(inputsB[k] - v)))).toBeGreaterThan(1e-3);
  });
});
