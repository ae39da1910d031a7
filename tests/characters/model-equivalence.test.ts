/**
 * Each character's model against the earlier versions its spec records as stepping the same
 * (`equivalentFingerprints`, kept verbatim in tests/fixtures/models/): under the same controls,
 * from a reset, every step lands on the same positions, velocities and sensor readings, bit for
 * bit, so a gait evolved on one replays on the other as it did. And every contact is an explicit
 * pair, with no geom left to MuJoCo's broad phase (the reason for the rewrite: a step 8–10 %
 * faster).
 */
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { readModelXml } from '../../src/characters/model-xml-node.ts';
import { characterIds, characters } from '../../src/characters/registry.ts';
import { modelFingerprint } from '../../src/core/model-fingerprint.ts';
import { createRng } from '../../src/core/random.ts';
import { Sim } from '../../src/sim/sim.ts';
import { loadMujoco, type Mujoco } from '../../wasm/mujoco.ts';

const SEQUENCES = 9;
const STEPS = 600;

let mj: Mujoco;
const live: Sim[] = [];
beforeAll(async () => {
  mj = await loadMujoco();
});
afterAll(() => {
  for (const sim of live.splice(0)) sim.dispose();
});

function open(xml: string, name: string): Sim {
  const sim = Sim.fromXml(mj, xml, name);
  live.push(sim);
  return sim;
}

/** Controls within each actuator's ctrlrange: uniform noise, smooth sines and bang-bang square waves, by turns (falls, rolls, legs crossing). */
function controlSequence(sim: Sim, seed: number): Float64Array {
  const range = sim.model.actuator_ctrlrange as Float64Array;
  const nu = range.length / 2;
  const rng = createRng(seed).fork('model equivalence');
  const waves = Array.from({ length: nu }, () => ({ f: rng.uniform(0.4, 3), p: rng.uniform(0, 2 * Math.PI) }));
  const ctrl = new Float64Array(STEPS * nu);
  for (let i = 0; i < STEPS; i++)
    for (let k = 0; k < nu; k++) {
      const wave = Math.sin(2 * Math.PI * waves[k].f * i * sim.timestep + waves[k].p);
      const u = seed % 3 === 0 ? rng.next() : seed % 3 === 1 ? 0.5 + 0.5 * wave : wave > 0 ? 1 : 0;
      ctrl[i * nu + k] = range[2 * k] + (range[2 * k + 1] - range[2 * k]) * u;
    }
  return ctrl;
}

/** The first step, quantity and index where the two differ, or '' where every step agrees bit for bit. */
function firstDifference(a: Sim, b: Sim, ctrl: Float64Array, touched: Set<string>): string {
  const nu = a.views.ctrl.length;
  a.reset();
  b.reset();
  for (let i = 0; i < STEPS; i++) {
    a.views.ctrl.set(ctrl.subarray(i * nu, (i + 1) * nu));
    b.views.ctrl.set(ctrl.subarray(i * nu, (i + 1) * nu));
    a.step();
    b.step();
    for (const q of ['qpos', 'qvel', 'sensordata'] as const) {
      const x = a.views[q];
      const y = b.views[q];
      for (let k = 0; k < x.length; k++) if (!Object.is(x[k], y[k])) return `step ${i}: ${q}[${k}] ${x[k]} against ${y[k]}`;
    }
    for (let c = 0; c < a.data.ncon; c++) {
      const contact = a.data.contact.get(c)!;
      touched.add(`${contact.geom1} ${contact.geom2}`);
      contact.delete();
    }
  }
  return '';
}

describe('the models against the earlier versions recorded as stepping the same', () => {
  for (const id of characterIds) {
    const spec = characters[id];
    for (const fingerprint of spec.equivalentFingerprints ?? []) {
      it(`${id}: ${fingerprint}, under ${SEQUENCES} control sequences of ${STEPS} steps`, () => {
        const earlierXml = readFileSync(new URL(`../fixtures/models/${id}-${fingerprint}.xml`, import.meta.url), 'utf8');
        expect(modelFingerprint(earlierXml), `tests/fixtures/models/${id}-${fingerprint}.xml is not that version`).toBe(fingerprint);
        const now = open(readModelXml(spec), id);
        const earlier = open(earlierXml, `${id} ${fingerprint}`);
        const touched = new Set<string>();
        for (let seed = 1; seed <= SEQUENCES; seed++) {
          expect(firstDifference(now, earlier, controlSequence(now, seed), touched), `sequence ${seed}: the model no longer steps as ${fingerprint} did; if its physics changed on purpose, take ${fingerprint} out of equivalentFingerprints`).toBe('');
        }
        // The sequences reached the contacts: three pairs in four touched at some step (not all:
        // the quadruped's head shields its neck), the quadruped's legs each other among them.
        expect(touched.size).toBeGreaterThanOrEqual(0.75 * now.model.npair);
        const floor = now.id('geom', 'floor');
        const selfPairs = Array.from({ length: now.model.npair }, (_, i) => (now.model.pair_geom1 as Int32Array)[i]).some((g) => g !== floor);
        if (selfPairs) expect([...touched].some((pair) => !pair.split(' ').includes(String(floor)))).toBe(true);
      }, 60_000);
    }
  }
});

describe('contacts', () => {
  for (const id of characterIds) {
    it(`${id}: every contact is an explicit pair, and the floor pairs with every other geom`, () => {
      const sim = open(readModelXml(characters[id]), id);
      const m = sim.model;
      const contype = m.geom_contype as Int32Array;
      const conaffinity = m.geom_conaffinity as Int32Array;
      // No geom is left to the broad phase.
      expect(Array.from(contype).every((v, g) => v === 0 && conaffinity[g] === 0)).toBe(true);
      const floor = sim.id('geom', 'floor');
      const pairs = Array.from({ length: m.npair }, (_, i) => [(m.pair_geom1 as Int32Array)[i], (m.pair_geom2 as Int32Array)[i]]);
      const paired = new Set(pairs.filter(([g1]) => g1 === floor).map(([, g2]) => g2));
      for (let g = 0; g < m.ngeom; g++) if (g !== floor) expect(paired.has(g), `geom ${g} does not touch the floor`).toBe(true);
      // In the order MuJoCo's filter found them (body pair, then geoms), which keeps the bits.
      const bodies = m.geom_bodyid as Int32Array;
      const key = ([g1, g2]: number[]) => [Math.min(bodies[g1], bodies[g2]), Math.max(bodies[g1], bodies[g2]), g1, g2];
      const lexical = (a: number[], b: number[]) => a.reduce((order, v, i) => order || v - b[i], 0);
      expect(pairs).toEqual([...pairs].sort((p, q) => lexical(key(p), key(q))));
    });
  }
});
