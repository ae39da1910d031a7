/**
 * `Viewer`: plays one `Sim` in real time on a canvas with zero control, restarting the
 * episode every few seconds. It owns the sim it is shown, the scene built from it and the
 * orbit controls, and frees all three when the next sim is shown or in `dispose()`; the
 * renderer lives as long as the viewer.
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { Sim } from '../sim/sim.ts';
import { createRenderer } from '../render/renderer.ts';
import { CharacterScene } from '../render/scene.ts';

/** Simulated seconds before the episode restarts from the initial pose. */
const EPISODE_SECONDS = 5;
/**
 * Most simulated time caught up in one frame. When the page falls further behind (a slow
 * machine, a background tab), the backlog is dropped and playback slows instead of stalling.
 */
const MAX_CATCH_UP_SECONDS = 0.25;

interface Shown {
  sim: Sim;
  scene: CharacterScene;
  controls: OrbitControls;
  /** Wall-clock time (ms, rAF clock) at which the sim's time was 0. */
  startMs: number | undefined;
  maxStepsPerFrame: number;
}

export class Viewer {
  private readonly renderer: THREE.WebGLRenderer;
  private shown: Shown | undefined;
  private frameRequest = 0;
  private width = 0;
  private height = 0;
  private disposed = false;

  /** `onFrame` is called after each frame is drawn, with the name of the sim shown. */
  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly onFrame: (simName: string) => void = () => {},
  ) {
    this.renderer = createRenderer(canvas);
  }

  /** Shows `sim` from its initial state, taking ownership of it. */
  show(sim: Sim): void {
    this.clear();
    sim.reset(); // also re-reads the views, which allocating this sim may have detached
    sim.views.ctrl.fill(0);
    const scene = new CharacterScene(sim.mj, sim.model);
    scene.update(sim.views.xpos, sim.views.xquat);
    const controls = new OrbitControls(scene.camera, this.canvas);
    controls.target.copy(scene.frame());
    controls.enableDamping = true;
    controls.update();
    this.width = this.height = 0; // the new camera needs its aspect set
    this.shown = { sim, scene, controls, startMs: undefined, maxStepsPerFrame: Math.ceil(MAX_CATCH_UP_SECONDS / sim.timestep) };
    if (!this.frameRequest) this.frameRequest = requestAnimationFrame(this.tick);
  }

  /** Stops and frees what is shown; the canvas keeps its last image. */
  clear(): void {
    cancelAnimationFrame(this.frameRequest);
    this.frameRequest = 0;
    const shown = this.shown;
    this.shown = undefined;
    if (!shown) return;
    shown.controls.dispose();
    shown.scene.dispose();
    shown.sim.dispose();
  }

  /** Frees the shown sim and scene, and the renderer. A second call does nothing. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.clear();
    this.renderer.dispose();
  }

  private readonly tick = (nowMs: number): void => {
    this.frameRequest = requestAnimationFrame(this.tick);
    const shown = this.shown;
    if (!shown) return;
    const { sim, scene } = shown;

    shown.startMs ??= nowMs;
    if (sim.time >= EPISODE_SECONDS) {
      sim.reset();
      shown.startMs = nowMs;
    }
    const wallSeconds = (nowMs - shown.startMs) / 1000;
    for (let n = 0; sim.time < wallSeconds && n < shown.maxStepsPerFrame; n++) sim.step();
    if (sim.time < wallSeconds) shown.startMs = nowMs - sim.time * 1000;

    this.fitToCanvas(scene);
    scene.update(sim.views.xpos, sim.views.xquat);
    shown.controls.update();
    scene.render(this.renderer);
    this.onFrame(sim.name);
  };

  /** Matches the drawing buffer and the camera to the canvas's CSS size when it changes. */
  private fitToCanvas(scene: CharacterScene): void {
    const { clientWidth: w, clientHeight: h } = this.canvas;
    if (w === this.width && h === this.height) return;
    this.width = w;
    this.height = h;
    this.renderer.setSize(w, h, false);
    scene.setAspect(w / Math.max(h, 1));
  }
}
