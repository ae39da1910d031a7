/**
 * Push or hold the replay's character with the mouse, as MuJoCo's viewer does: ctrl+drag a
 * body and a spring-damper pulls the point grabbed towards the mouse, on the plane through
 * that point facing the camera. The force goes into MjData's `xfrc_applied` before every
 * physics step, at the body's centre of mass with the torque of its lever arm; releasing the
 * mouse clears it. A plain drag still orbits.
 *
 * The episode then no longer is the genome's evaluation: the replay marks itself perturbed,
 * and restarting it (or its next episode) replays the genome exactly again, since MuJoCo's
 * reset zeroes `xfrc_applied`.
 */
import * as THREE from 'three';
import type { CharacterScene } from '../render/scene.ts';
import type { Sim } from '../sim/sim.ts';

/** MuJoCo's default `visual/map stiffness` (1/s²): spring force per metre per kg of the subtree grabbed. */
const STIFFNESS = 100;

/** What the drag needs of the view: the scene to pick in, its camera, and the orbit controls to pause. */
export interface PushView {
  scene: CharacterScene;
  controls: { enabled: boolean };
  sim: Sim;
}

/** The spring between a point of a body and a target point in the world. */
export class Spring {
  readonly target = new THREE.Vector3();
  /** The grabbed point in the body's frame. */
  private readonly local = new THREE.Vector3();
  private readonly point = new THREE.Vector3();
  private readonly previous = new THREE.Vector3();
  private hasPrevious = false;
  private readonly q = new THREE.Quaternion();

  constructor(
    readonly body: number,
    sim: Sim,
    worldPoint: THREE.Vector3,
  ) {
    const { xpos, xquat } = sim.views;
    this.q.set(xquat[4 * body + 1], xquat[4 * body + 2], xquat[4 * body + 3], xquat[4 * body]).invert();
    this.local.set(worldPoint.x - xpos[3 * body], worldPoint.y - xpos[3 * body + 1], worldPoint.z - xpos[3 * body + 2]).applyQuaternion(this.q);
    this.target.copy(worldPoint);
  }

  /**
   * Writes the spring's force and torque into `xfrc_applied` for the next step: stiffness
   * `STIFFNESS × m`, critically damped for the subtree mass m, the grabbed point's velocity
   * taken from its motion since the previous step.
   */
  apply(sim: Sim): void {
    const b = this.body;
    const { xpos, xquat } = sim.views;
    const data = sim.data;
    this.q.set(xquat[4 * b + 1], xquat[4 * b + 2], xquat[4 * b + 3], xquat[4 * b]);
    this.point.copy(this.local).applyQuaternion(this.q).add(new THREE.Vector3(xpos[3 * b], xpos[3 * b + 1], xpos[3 * b + 2]));
    const mass = (sim.model.body_subtreemass as Float64Array)[b];
    const k = STIFFNESS * mass;
    const c = 2 * Math.sqrt(STIFFNESS) * mass;
    const velocity = this.hasPrevious ? this.point.clone().sub(this.previous).divideScalar(sim.timestep) : new THREE.Vector3();
    this.previous.copy(this.point);
    this.hasPrevious = true;
    const force = this.target.clone().sub(this.point).multiplyScalar(k).addScaledVector(velocity, -c);
    const xipos = data.xipos as Float64Array;
    const arm = this.point.clone().sub(new THREE.Vector3(xipos[3 * b], xipos[3 * b + 1], xipos[3 * b + 2]));
    const torque = arm.cross(force);
    // A view into the WebAssembly heap, fetched now: an earlier one may have been detached.
    (data.xfrc_applied as Float64Array).set([force.x, force.y, force.z, torque.x, torque.y, torque.z], 6 * b);
  }

  /** Zeroes the body's applied force. */
  clear(sim: Sim): void {
    (sim.data.xfrc_applied as Float64Array).fill(0, 6 * this.body, 6 * this.body + 6);
  }
}

/**
 * The pointer side: ctrl+pointerdown on a body grabs it (the orbit controls pause), moving
 * moves the target on the camera-facing plane, pointerup releases. It listens in the capture
 * phase, so a grab never reaches the orbit controls.
 */
export class PushControl {
  spring: Spring | undefined;
  private readonly raycaster = new THREE.Raycaster();
  private readonly plane = new THREE.Plane();
  private readonly ndc = new THREE.Vector2();
  private grabbedSim: Sim | undefined;
  private pointer = -1;

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly view: () => PushView | undefined,
    private readonly onChange: (spring: Spring | undefined) => void = () => {},
  ) {
    canvas.addEventListener('pointerdown', this.down, { capture: true });
    canvas.addEventListener('pointermove', this.move);
    canvas.addEventListener('pointerup', this.up);
    canvas.addEventListener('pointercancel', this.up);
  }

  /** Lets go (the force is cleared) — on release, and when the replay restarts. */
  release(): void {
    const spring = this.spring;
    if (!spring) return;
    this.spring = undefined;
    if (this.grabbedSim && !this.grabbedSim.isDisposed) spring.clear(this.grabbedSim);
    this.grabbedSim = undefined;
    const v = this.view();
    if (v) v.controls.enabled = true;
    if (this.pointer >= 0 && this.canvas.hasPointerCapture(this.pointer)) this.canvas.releasePointerCapture(this.pointer);
    this.pointer = -1;
    this.onChange(undefined);
  }

  dispose(): void {
    this.release();
    this.canvas.removeEventListener('pointerdown', this.down, { capture: true });
    this.canvas.removeEventListener('pointermove', this.move);
    this.canvas.removeEventListener('pointerup', this.up);
    this.canvas.removeEventListener('pointercancel', this.up);
  }

  private readonly down = (e: PointerEvent): void => {
    if (!e.ctrlKey || e.button !== 0) return;
    const v = this.view();
    if (!v) return;
    this.aim(e, v);
    const hit = v.scene.pick(this.raycaster);
    if (!hit) return;
    e.preventDefault();
    e.stopImmediatePropagation(); // the orbit controls never see this drag
    this.release();
    this.spring = new Spring(hit.body, v.sim, hit.point);
    this.grabbedSim = v.sim;
    this.plane.setFromNormalAndCoplanarPoint(v.scene.camera.getWorldDirection(new THREE.Vector3()), hit.point);
    v.controls.enabled = false;
    this.pointer = e.pointerId;
    this.canvas.setPointerCapture(e.pointerId);
    this.onChange(this.spring);
  };

  private readonly move = (e: PointerEvent): void => {
    const v = this.view();
    if (!this.spring || e.pointerId !== this.pointer || !v) return;
    this.aim(e, v);
    this.raycaster.ray.intersectPlane(this.plane, this.spring.target);
  };

  private readonly up = (e: PointerEvent): void => {
    if (e.pointerId === this.pointer) this.release();
  };

  private aim(e: PointerEvent, v: PushView): void {
    const r = this.canvas.getBoundingClientRect();
    this.ndc.set(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
    this.raycaster.setFromCamera(this.ndc, v.scene.camera);
  }
}
