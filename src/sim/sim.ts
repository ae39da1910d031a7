/**
 * `Sim` owns one MjModel and one MjData and frees both, once, in `dispose()`.
 *
 * It caches the typed-array views it reads every step: a getter such as `data.qpos` costs
 * about 0.5 µs a call, as much as a controller step. The views are live windows into the
 * WebAssembly heap and become detached when the heap grows (another model or data allocated
 * in this thread), so `views` and `reset()` re-read them when they find them detached (seven
 * getters, 3.5 µs an episode): what an episode reads each step does not allocate, but a heap
 * that grows in the middle of one (MuJoCo's warning counters are read now and then) must not
 * leave it reading nothing.
 */
import { compileModel, deleteHandle, makeData, readWarnings, type MjData, type MjModel, type Mujoco } from '../../wasm/mujoco.ts';

export type ObjType = 'body' | 'joint' | 'geom' | 'site' | 'actuator' | 'sensor';

/** Live views into MjData/MjModel arrays; valid until the heap grows (read them from `Sim.views`). */
export interface SimViews {
  qpos: Float64Array;
  qvel: Float64Array;
  qacc: Float64Array;
  ctrl: Float64Array;
  sensordata: Float64Array;
  /** Body positions, 3 per body, world frame. */
  xpos: Float64Array;
  /** Body orientations as quaternions (w, x, y, z), 4 per body. */
  xquat: Float64Array;
}

export class Sim {
  readonly model: MjModel;
  readonly data: MjData;
  /** Physics time step in seconds (model.opt.timestep). */
  readonly timestep: number;
  private cached: SimViews;
  private disposed = false;

  private constructor(
    readonly mj: Mujoco,
    model: MjModel,
    readonly name: string,
  ) {
    this.model = model;
    try {
      this.data = makeData(mj, model);
    } catch (err) {
      deleteHandle(model);
      throw err;
    }
    const opt = model.opt;
    try {
      this.timestep = opt.timestep;
    } finally {
      opt.delete();
    }
    this.cached = this.readViews();
  }

  /** Compiles `xml` (errors name `name`) and allocates its data. */
  static fromXml(mj: Mujoco, xml: string, name: string): Sim {
    return new Sim(mj, compileModel(mj, xml, name), name);
  }

  /**
   * The views, re-read if the heap has grown since (any allocation on it may grow it, which
   * detaches every view; an episode that kept reading detached views would read nothing).
   */
  get views(): SimViews {
    if (this.cached.qpos.length === 0) this.cached = this.readViews();
    return this.cached;
  }

  get time(): number {
    return this.data.time;
  }

  /** Resets to the model's initial state (qpos0) and zero control. */
  reset(): void {
    this.assertLive();
    this.mj.mj_resetData(this.model, this.data);
    // The views stay valid across a reset (the arrays do not move); only a grown heap detaches them.
    if (this.cached.qpos.length === 0) this.cached = this.readViews();
    this.mj.mj_forward(this.model, this.data);
  }

  /** Recomputes derived quantities (positions, sensors) after qpos/qvel were written. */
  forward(): void {
    this.mj.mj_forward(this.model, this.data);
  }

  step(): void {
    this.mj.mj_step(this.model, this.data);
  }

  /** MuJoCo's warning counters since the last reset: a copy, so not for every step. */
  warnings(): Record<string, number> {
    this.assertLive();
    return readWarnings(this.mj, this.data);
  }

  /** Id of a named object, or -1 when the model has none of that name. */
  id(type: ObjType, name: string): number {
    return this.mj.mj_name2id(this.model, this.objType(type), name);
  }

  /** Name of object `id` of the given type, or '' when unnamed. */
  nameOf(type: ObjType, id: number): string {
    return this.mj.mj_id2name(this.model, this.objType(type), id) ?? '';
  }

  private objType(type: ObjType): number {
    const objTypes = this.mj.mjtObj as unknown as Record<string, { value: number }>;
    return objTypes[`mjOBJ_${type.toUpperCase()}`].value;
  }

  get isDisposed(): boolean {
    return this.disposed;
  }

  /** Frees the MjData and the MjModel. A second call does nothing. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    deleteHandle(this.data);
    deleteHandle(this.model);
  }

  private readViews(): SimViews {
    const d = this.data;
    return {
      qpos: d.qpos,
      qvel: d.qvel,
      qacc: d.qacc,
      ctrl: d.ctrl,
      sensordata: d.sensordata,
      xpos: d.xpos,
      xquat: d.xquat,
    };
  }

  private assertLive(): void {
    if (this.disposed) throw new Error(`Sim '${this.name}' was disposed`);
  }
}
