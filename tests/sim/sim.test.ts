import { afterEach, describe, expect, it } from 'vitest';
import { Sim } from '../../src/sim/sim.ts';
import { ModelError, loadMujoco } from '../../wasm/mujoco.ts';
import { BALL_XML, BROKEN_XML } from '../fixtures/models.ts';

describe('Sim', () => {
  const sims: Sim[] = [];
  afterEach(() => {
    for (const s of sims.splice(0)) s.dispose();
  });
  const make = async () => {
    const sim = Sim.fromXml(await loadMujoco(), BALL_XML, 'ball');
    sims.push(sim);
    return sim;
  };

  it('steps, resets to the initial state and reads cached views', async () => {
    const sim = await make();
    expect(sim.timestep).toBe(0.005);
    const { qpos } = sim.views;
    expect(qpos[2]).toBe(0.5);
    for (let i = 0; i < 100; i++) sim.step();
    expect(sim.views.qpos[2]).toBeLessThan(0.5);
    expect(sim.time).toBeCloseTo(0.5, 10);
    sim.reset();
    expect(sim.views.qpos[2]).toBe(0.5);
    expect(sim.time).toBe(0);
  });

  it('keeps working after the heap grows under it', async () => {
    const sim = await make();
    sim.reset();
    const buffer = sim.views.qpos.buffer;
    // Data with a large arena grows the heap, which detaches every view taken before.
    const large = BALL_XML.replace('<size memory="64K"/>', '<size memory="96M"/>');
    const mj = await loadMujoco();
    for (let i = 0; i < 4 && buffer.byteLength > 0; i++) sims.push(Sim.fromXml(mj, large, 'ball'));
    expect(buffer.byteLength).toBe(0);
    expect(sim.views.qpos.length).toBe(7); // re-read, on the grown heap
    expect(sim.views.qpos[2]).toBe(0.5);
    for (let i = 0; i < 10; i++) sim.step();
    expect(sim.views.qpos[2]).toBeLessThan(0.5);
    sim.reset();
    expect(sim.views.qpos[2]).toBe(0.5);
  });

  it('resolves names to ids', async () => {
    const sim = await make();
    expect(sim.id('body', 'ball')).toBe(1);
    expect(sim.id('geom', 'floor')).toBe(0);
    expect(sim.id('body', 'nope')).toBe(-1);
    expect(sim.nameOf('body', 1)).toBe('ball');
  });

  it('dispose frees its handles once; a second call is harmless', async () => {
    const sim = Sim.fromXml(await loadMujoco(), BALL_XML, 'ball');
    sim.dispose();
    expect(sim.isDisposed).toBe(true);
    expect(() => sim.dispose()).not.toThrow();
    expect(() => sim.reset()).toThrow(/disposed/);
    // The handles are really gone: embind refuses to use a deleted object.
    expect(() => sim.data.time).toThrow();
  });

  it('names the model when its MJCF is broken', async () => {
    const mj = await loadMujoco();
    expect(() => Sim.fromXml(mj, BROKEN_XML, 'broken')).toThrow(ModelError);
    expect(() => Sim.fromXml(mj, BROKEN_XML, 'broken')).toThrow(/Model 'broken' failed to compile: MuJoCo Error/);
  });
});
