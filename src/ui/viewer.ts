/**
 * `Viewer`: draws the replay every animation frame. For each Sim the replay shows it builds a
 * scene once (bodies, geoms, foot lights, target marker) and afterwards only moves them; orbit
 * controls and a follow camera steer the view; the canvas's CSS size sets the drawing size.
 * It owns the renderer and what it built, and frees them in `dispose()`.
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { targetAt } from '../core/fitness.ts';
import { FootLights } from '../render/feet.ts';
import { FollowCamera } from '../render/follow.ts';
import { placeForVr } from '../render/vr.ts';
import { createRenderer } from '../render/renderer.ts';
import { CharacterScene } from '../render/scene.ts';
import { TargetMarker } from '../render/target.ts';
import type { Sim } from '../sim/sim.ts';
import type { Replay } from './replay.ts';

/** Points per simulated second on the drawn target path. */
const PATH_SAMPLES_PER_SECOND = 10;

interface Built {
  sim: Sim;
  scene: CharacterScene;
  controls: OrbitControls;
  follow: FollowCamera;
  target: TargetMarker;
  feet: FootLights;
  headBody: number;
  /** The replay's episode number whose target path is drawn. */
  pathOf: number;
}

export interface FrameInfo {
  /** Frames drawn per second, over the last second. */
  fps: number;
  /** Character drawn. */
  character: string;
}

export interface ViewOptions {
  followCamera: boolean;
  showTarget: boolean;
}

export class Viewer {
  /** Read every frame; the settings panel toggles them. */
  readonly options: ViewOptions = { followCamera: true, showTarget: true };
  /** Drawn through `setAnimationLoop`, so a WebXR session (src/render/vr.ts) drives the frames while it presents. */
  readonly renderer: THREE.WebGLRenderer;
  private built: Built | undefined;
  private width = 0;
  private height = 0;
  private lastMs: number | undefined;
  private fpsWindow = { startMs: 0, frames: 0, fps: NaN };
  private readonly targetPoint = new Float64Array(3);
  private disposed = false;
  /** While set, the drawing buffer's size in pixels whatever the canvas's CSS size (video recording). */
  private fixedSize: { width: number; height: number; pixelRatio: number } | undefined;
  /** CSS pixels at the canvas's top that the page covers (the HUD of a narrow window); the character is framed in the rest. */
  private coveredTop = 0;
  /** Called right after each frame is drawn, while its pixels can still be copied (video recording). */
  readonly afterRender = new Set<() => void>();

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly replay: Replay,
    private readonly onFrame: (info: FrameInfo) => void = () => {},
  ) {
    this.renderer = createRenderer(canvas);
    this.renderer.setAnimationLoop(this.tick);
  }

  /** What a push needs (src/ui/push.ts): the scene drawn, its orbit controls and its Sim. */
  get shown(): { scene: CharacterScene; controls: OrbitControls; sim: Sim } | undefined {
    return this.built && { scene: this.built.scene, controls: this.built.controls, sim: this.built.sim };
  }

  /** Draws `width` × `height` pixels from the next frame on, whatever the canvas's size; no size goes back to it. */
  setDrawingSize(size?: { width: number; height: number }): void {
    const pixelRatio = this.fixedSize?.pixelRatio ?? this.renderer.getPixelRatio();
    this.fixedSize = size && { ...size, pixelRatio };
    this.renderer.setPixelRatio(size ? 1 : pixelRatio);
    this.width = this.height = 0;
  }

  /** How far down the page covers the view (CSS pixels from its top): the camera centres the character below. */
  setCoveredTop(px: number): void {
    if (px === this.coveredTop) return;
    this.coveredTop = px;
    this.width = this.height = 0; // the projection is set anew on the next frame
  }

  /** Points the camera at the character again. */
  reframe(): void {
    const b = this.built;
    if (!b) return;
    b.controls.target.copy(b.scene.frame());
    b.controls.update();
  }

  /** Stops drawing and frees the scene and the renderer. A second call does nothing. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.renderer.setAnimationLoop(null);
    this.teardown();
    this.renderer.dispose();
  }

  private readonly tick = (nowMs: number): void => {
    const dt = this.lastMs === undefined ? 0 : (nowMs - this.lastMs) / 1000;
    this.lastMs = nowMs;
    this.replay.advance(nowMs);
    const sim = this.replay.sim;
    if (!sim) return;
    if (this.built?.sim !== sim) this.build(sim);
    const b = this.built!;

    const { xpos, xquat } = sim.views;
    b.scene.update(xpos, xquat);
    this.drawMarkers(b);
    const head = 3 * b.headBody;
    b.follow.enabled = this.options.followCamera;
    b.follow.update(xpos[head], xpos[head + 1], dt);
    placeForVr(b.scene.scene, this.renderer.xr.isPresenting, b.follow.point.x, b.follow.point.y);
    b.scene.setFocus(b.follow.point.x, b.follow.point.y);
    b.controls.update();
    this.canvas.dataset.azimuth = b.controls.getAzimuthalAngle().toFixed(4); // where the camera looks from, for tests
    this.fitToCanvas(b.scene);
    b.scene.render(this.renderer);
    for (const f of this.afterRender) f();
    this.countFrame(nowMs);
    this.onFrame({ fps: this.fpsWindow.fps, character: sim.name });
  };

  private drawMarkers(b: Built): void {
    const { episode, item, spec } = this.replay;
    if (!episode || !item || !spec) {
      b.target.visible = false;
      b.feet.clear();
      return;
    }
    const fitness = item.settings.fitness;
    const [x0, y0, z0] = episode.headStart;
    b.target.visible = this.options.showTarget;
    b.target.setRadius(fitness.radius);
    if (b.pathOf !== this.replay.episodeNumber) {
      b.pathOf = this.replay.episodeNumber;
      const seconds = item.settings.episode.seconds;
      const n = Math.max(2, Math.ceil(seconds * PATH_SAMPLES_PER_SECOND) + 1);
      const xy = new Float64Array(2 * n);
      for (let i = 0; i < n; i++) {
        targetAt(fitness, (i / (n - 1)) * seconds, x0, y0, z0, this.targetPoint);
        xy[2 * i] = this.targetPoint[0];
        xy[2 * i + 1] = this.targetPoint[1];
      }
      b.target.setPath(xy);
    }
    targetAt(fitness, episode.time, x0, y0, z0, this.targetPoint);
    b.target.update(this.targetPoint[0], this.targetPoint[1], this.targetPoint[2]);
    for (let f = 0; f < episode.footForces.length; f++) b.feet.set(f, episode.footForces[f] > fitness.contactThreshold);
  }

  private build(sim: Sim): void {
    this.teardown();
    const spec = this.replay.spec!;
    const scene = new CharacterScene(sim.mj, sim.model);
    scene.update(sim.views.xpos, sim.views.xquat);
    const controls = new OrbitControls(scene.camera, this.canvas);
    controls.target.copy(scene.frame());
    controls.enableDamping = true;
    // By keyboard too, where the view can take the focus (the page's): shift + arrows orbit, arrows pan.
    controls.listenToKeyEvents(this.canvas);
    controls.update();
    const sensorSite = sim.model.sensor_objid as Int32Array;
    const sites = spec.feet.map((f) => {
      const sensor = sim.id('sensor', f.touchSensor);
      return sensor < 0 ? -1 : sensorSite[sensor];
    });
    const feet = new FootLights(sim.mj, sim.model, scene, sites);
    const target = new TargetMarker(scene.scene);
    target.visible = false;
    this.width = this.height = 0; // the new camera needs its aspect set
    this.built = { sim, scene, controls, follow: new FollowCamera(scene.camera, controls), target, feet, headBody: sim.id('body', spec.headBody), pathOf: -1 };
  }

  private teardown(): void {
    const b = this.built;
    this.built = undefined;
    if (!b) return;
    b.controls.dispose();
    b.target.dispose();
    b.feet.dispose();
    b.scene.dispose();
  }

  private countFrame(nowMs: number): void {
    const w = this.fpsWindow;
    if (w.frames === 0) w.startMs = nowMs;
    w.frames++;
    if (nowMs - w.startMs >= 1000) {
      w.fps = ((w.frames - 1) * 1000) / (nowMs - w.startMs);
      w.frames = 0;
    }
  }

  /** Matches the drawing buffer and the camera to the canvas's CSS size when it changes. */
  private fitToCanvas(scene: CharacterScene): void {
    const { width: w, height: h } = this.fixedSize ?? { width: this.canvas.clientWidth, height: this.canvas.clientHeight };
    if (w === this.width && h === this.height) return;
    this.width = w;
    this.height = h;
    this.renderer.setSize(w, h, false);
    scene.setAspect(w / Math.max(h, 1));
    // The view the whole canvas would show, scaled by k into the part not covered (centred across
    // it, the sides widened): the canvas is then a larger window on that view. A recording (a
    // fixed size) is the whole frame.
    const top = this.fixedSize ? 0 : Math.min(this.coveredTop, 0.8 * h);
    const k = (h - top) / h;
    if (top > 0) scene.camera.setViewOffset(w, h, -((1 - k) * w) / 2 / k, -top / k, w / k, h / k);
    else scene.camera.clearViewOffset();
  }
}
