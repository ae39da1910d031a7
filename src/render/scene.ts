/**
 * `CharacterScene`: a three.js scene built once from an MjModel, then only posed.
 *
 * One `THREE.Group` per body, placed in the world frame from `xpos`/`xquat` each frame; one
 * mesh per visible geom, fixed inside its body's group at `geom_pos`/`geom_quat`. Geom types
 * are mapped through the module's own `mjtGeom` enum values, never literal numbers. The world
 * is z-up like MuJoCo's. The scene owns every geometry and material it made and frees them,
 * once, in `dispose()`. It queries no DOM: the caller passes the renderer to `render()`.
 */
import * as THREE from 'three';
import type { MjModel, Mujoco } from '../../wasm/mujoco.ts';
import { geomTypes, isVisibleGeom, readGeoms, shapeGeometry, type GeomTypes } from './geometry.ts';

/** Ground grid: cell size and how far it reaches (m). */
const GRID_CELL = 0.5;
const GRID_HALF_EXTENT = 10;
/** Half-width (m) of the square the sun's shadow camera covers around its target. */
const SHADOW_HALF_EXTENT = 4;
/** The sun's place relative to the point it shines at: high, to the front-left. */
const SUN_OFFSET = new THREE.Vector3(3, -4, 8);

export class CharacterScene {
  readonly scene = new THREE.Scene();
  /** z-up perspective camera; `frame()` points it at the character. */
  readonly camera = new THREE.PerspectiveCamera(40, 1, 0.02, 200);
  /** Ids of geoms whose type this scene does not draw (mesh, height field, SDF). */
  readonly skippedGeoms: number[] = [];

  private readonly bodies: THREE.Group[] = [];
  /** Meshes of the character, i.e. all but planes: what `frame()` fits into view. */
  private readonly characterMeshes: THREE.Mesh[] = [];
  private readonly geometries: THREE.BufferGeometry[] = [];
  private readonly materials: THREE.Material[] = [];
  private readonly sun = new THREE.DirectionalLight(0xffffff, 2.2);
  private readonly grids: THREE.LineSegments[] = [];
  private disposed = false;

  constructor(mj: Mujoco, model: MjModel) {
    this.camera.up.set(0, 0, 1);
    this.scene.background = new THREE.Color(0xdde6ee);
    this.addLights();

    for (let b = 0; b < model.nbody; b++) {
      const group = new THREE.Group();
      group.name = `body ${b}`;
      this.bodies.push(group);
      this.scene.add(group);
    }
    this.addGeoms(geomTypes(mj), model);
  }

  /** Poses every body from MuJoCo's world-frame positions and (w, x, y, z) quaternions. */
  update(xpos: ArrayLike<number>, xquat: ArrayLike<number>): void {
    for (let b = 0; b < this.bodies.length; b++) {
      const group = this.bodies[b];
      group.position.set(xpos[3 * b], xpos[3 * b + 1], xpos[3 * b + 2]);
      group.quaternion.set(xquat[4 * b + 1], xquat[4 * b + 2], xquat[4 * b + 3], xquat[4 * b]);
    }
  }

  /** The body whose mesh a ray meets first, and where; undefined for none (or the world's geoms). */
  pick(raycaster: THREE.Raycaster): { body: number; point: THREE.Vector3 } | undefined {
    const hit = raycaster.intersectObjects(this.characterMeshes, false)[0];
    const body = hit ? this.bodies.indexOf(hit.object.parent as THREE.Group) : -1;
    return body > 0 ? { body, point: hit.point.clone() } : undefined;
  }

  /** The group of body `b`, for markers that move with it. */
  bodyGroup(b: number): THREE.Group {
    return this.bodies[b];
  }

  /**
   * Centres the sun's shadow and the ground grid on (x, y), so both stay around a character
   * that walks away from the origin. The grid moves by whole cells, so it does not slide.
   */
  setFocus(x: number, y: number): void {
    this.sun.position.set(x + SUN_OFFSET.x, y + SUN_OFFSET.y, SUN_OFFSET.z);
    this.sun.target.position.set(x, y, 0);
    for (const grid of this.grids) grid.position.set(Math.round(x / GRID_CELL) * GRID_CELL, Math.round(y / GRID_CELL) * GRID_CELL, grid.position.z);
  }

  /**
   * Places the camera so the character, as last posed, fills the view from the front-left
   * (the character walks along +x). Returns the point looked at, for orbit controls.
   */
  frame(): THREE.Vector3 {
    this.scene.updateMatrixWorld(true);
    const box = new THREE.Box3();
    for (const mesh of this.characterMeshes) box.expandByObject(mesh);
    const sphere = box.isEmpty() ? new THREE.Sphere(new THREE.Vector3(), 1) : box.getBoundingSphere(new THREE.Sphere());
    const halfFov = THREE.MathUtils.degToRad(this.camera.fov / 2);
    const distance = (1.4 * Math.max(sphere.radius, 0.2)) / Math.sin(halfFov);
    const direction = new THREE.Vector3(0.55, -1, 0.35).normalize();
    this.camera.position.copy(sphere.center).addScaledVector(direction, distance);
    this.camera.lookAt(sphere.center);
    return sphere.center.clone();
  }

  setAspect(aspect: number): void {
    this.camera.aspect = aspect;
    this.camera.updateProjectionMatrix();
  }

  render(renderer: THREE.WebGLRenderer): void {
    renderer.render(this.scene, this.camera);
  }

  /** Frees every geometry, material and shadow map this scene made. A second call does nothing. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    for (const g of this.geometries) g.dispose();
    for (const m of this.materials) m.dispose();
    this.sun.dispose();
    this.scene.clear();
  }

  private addLights(): void {
    // Sky/ground fill; a hemisphere light's "up" is its position, so point it along +z.
    const fill = new THREE.HemisphereLight(0xf2f6ff, 0x8a7f70, 1.1);
    fill.position.set(0, 0, 1);
    this.scene.add(fill);

    // The sun, high and to the front-left, so shadows fall behind the character on the floor.
    this.sun.position.copy(SUN_OFFSET);
    this.sun.castShadow = true;
    const cam = this.sun.shadow.camera;
    cam.left = cam.bottom = -SHADOW_HALF_EXTENT;
    cam.right = cam.top = SHADOW_HALF_EXTENT;
    cam.near = 0.5;
    cam.far = 20;
    this.sun.shadow.mapSize.set(1024, 1024); // 8 mm per texel over the 8 m square; 2048² halves the frame rate of software rendering
    this.sun.shadow.bias = -0.0005;
    this.sun.shadow.normalBias = 0.01; // no self-shadow speckle where light grazes curved geoms
    this.sun.shadow.radius = 3; // PCF filter width: softer shadow edges
    this.scene.add(this.sun, this.sun.target);
  }

  private addGeoms(types: GeomTypes, model: MjModel): void {
    // Model arrays are live views into the WebAssembly heap: read them here, keep nothing.
    const geoms = readGeoms(model);
    const { type, size, pos, quat, bodyId, rgba } = geoms;

    for (let i = 0; i < geoms.count; i++) {
      if (!isVisibleGeom(geoms, i)) continue;
      const alpha = rgba[4 * i + 3];
      const s: [number, number, number] = [size[3 * i], size[3 * i + 1], size[3 * i + 2]];
      const made = shapeGeometry(types, type[i], s);
      const geometry = made && this.own(made);
      if (!geometry) {
        this.skippedGeoms.push(i);
        continue;
      }
      const isPlane = type[i] === types.plane;
      const material = this.own(
        new THREE.MeshStandardMaterial({
          color: new THREE.Color().setRGB(rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2], THREE.SRGBColorSpace),
          opacity: alpha,
          transparent: alpha < 1,
          roughness: isPlane ? 0.95 : 0.6,
          metalness: 0,
        }),
      );
      const mesh = new THREE.Mesh(geometry, material);
      mesh.name = `geom ${i}`;
      mesh.position.set(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
      mesh.quaternion.set(quat[4 * i + 1], quat[4 * i + 2], quat[4 * i + 3], quat[4 * i]);
      mesh.receiveShadow = true;
      if (isPlane) {
        mesh.add(this.makeGrid(s));
      } else {
        mesh.castShadow = true;
        this.characterMeshes.push(mesh);
      }
      this.bodies[bodyId[i]].add(mesh);
    }
  }

  /** Per-geom rgba, taking the material's colour where a geom has one (as MuJoCo does). */
  /**
   * Grid lines on a plane, a millimetre above it so they do not flicker against it. Each line
   * is cut into cell-long segments: SwiftShader (headless Chromium) drops a whole line that
   * crosses the camera's near plane, which long lines running past the camera do.
   */
  private makeGrid([s0, s1]: [number, number, number]): THREE.LineSegments {
    const half = Math.min(GRID_HALF_EXTENT, Math.max(s0, s1) > 0 ? Math.max(s0, s1) : GRID_HALF_EXTENT);
    const cells = Math.max(1, Math.round((2 * half) / GRID_CELL));
    const step = (2 * half) / cells;
    const points: number[] = [];
    for (let i = 0; i <= cells; i++) {
      const u = -half + i * step;
      for (let j = 0; j < cells; j++) {
        const a = -half + j * step;
        points.push(u, a, 0, u, a + step, 0); // along y
        points.push(a, u, 0, a + step, u, 0); // along x
      }
    }
    const geometry = this.own(new THREE.BufferGeometry());
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
    const material = this.own(new THREE.LineBasicMaterial({ color: 0x9aa0a8 }));
    const grid = new THREE.LineSegments(geometry, material);
    grid.position.z = 0.001;
    this.grids.push(grid);
    return grid;
  }

  private own<T extends THREE.BufferGeometry | THREE.Material>(resource: T): T {
    if (resource instanceof THREE.Material) this.materials.push(resource);
    else this.geometries.push(resource);
    return resource;
  }
}
