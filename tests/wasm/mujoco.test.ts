import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { MUJOCO_VERSION, ModelError, compileModel, heapBytes, loadMujoco, makeData, readWarnings } from '../../wasm/mujoco.ts';
import { BALL_XML, BROKEN_XML } from '../fixtures/models.ts';

describe('the MuJoCo door', () => {
  it('is pinned to the version that package.json installs', () => {
    const pkg = JSON.parse(readFileSync(new URL('../../package.json', import.meta.url), 'utf8'));
    expect(pkg.dependencies['@mujoco/mujoco']).toBe(MUJOCO_VERSION);
    const installed = JSON.parse(readFileSync(new URL('../../node_modules/@mujoco/mujoco/package.json', import.meta.url), 'utf8'));
    expect(installed.version).toBe(MUJOCO_VERSION);
  });

  it('loads the module once per thread', async () => {
    const a = await loadMujoco();
    const b = await loadMujoco();
    expect(a).toBe(b);
    expect(typeof a.mj_step).toBe('function');
  });

  it('compiles an MJCF string and steps it', async () => {
    const mj = await loadMujoco();
    const model = compileModel(mj, BALL_XML, 'ball');
    const data = makeData(mj, model);
    try {
      expect(model.nq).toBe(7);
      for (let i = 0; i < 400; i++) mj.mj_step(model, data);
      expect((data.qpos as Float64Array)[2]).toBeCloseTo(0.1, 2); // resting on the floor
      expect(readWarnings(mj, data)).toEqual({});
      expect(heapBytes(data)).toBeGreaterThan(0);
    } finally {
      data.delete();
      model.delete();
    }
  });

  it('names the model and carries MuJoCo’s message when compilation fails', async () => {
    const mj = await loadMujoco();
    let caught: unknown;
    try {
      compileModel(mj, BROKEN_XML, 'broken-fixture');
    } catch (err) {
      caught = err;
    }
    expect(caught).toBeInstanceOf(ModelError);
    const e = caught as ModelError;
    expect(e.modelName).toBe('broken-fixture');
    expect(e.message).toMatch(/^Model 'broken-fixture' failed to compile: MuJoCo Error: /);
    expect(e.mujocoMessage).toMatch(/size/i);
  });

  it('reads the warning counters without leaking: 100 000 reads leave the heap as it was', async () => {
    const mj = await loadMujoco();
    const model = compileModel(mj, BALL_XML, 'ball');
    const data = makeData(mj, model);
    try {
      const heap = heapBytes(data);
      // Each element handle used to stay on the heap: it grew after about 70 000 reads.
      for (let i = 0; i < 100_000; i++) readWarnings(mj, data);
      expect(heapBytes(data)).toBe(heap);
    } finally {
      data.delete();
      model.delete();
    }
  });

  it('reports MuJoCo warnings by name', async () => {
    const mj = await loadMujoco();
    const model = compileModel(mj, BALL_XML, 'ball');
    const data = makeData(mj, model);
    try {
      (data.qvel as Float64Array)[0] = Number.NaN;
      mj.mj_step(model, data);
      expect(readWarnings(mj, data)).toHaveProperty('BADQVEL');
    } finally {
      data.delete();
      model.delete();
    }
  });
});
