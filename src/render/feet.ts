/**
 * Foot-contact lights: a glowing copy of each foot's touch-sensor site (the sole), shown while
 * that foot touches the ground. Built once from the model; `set` only toggles visibility.
 */
import * as THREE from 'three';
import type { MjModel, Mujoco } from '../../wasm/mujoco.ts';
import { geomTypes, shapeGeometry } from './geometry.ts';
import type { CharacterScene } from './scene.ts';

/** A lit sole is drawn this much larger than its site, so it shows around the foot. */
const GROW = 1.15;

export class FootLights {
  private readonly meshes: (THREE.Mesh | undefined)[] = [];
  private readonly geometries: THREE.BufferGeometry[] = [];
  private readonly material = new THREE.MeshStandardMaterial({
    color: 0x7cff4f,
    emissive: 0x5ce02f,
    emissiveIntensity: 1.2,
    transparent: true,
    opacity: 0.85,
  });
  private disposed = false;

  /** `siteIds[f]` is the site of foot f's touch sensor. */
  constructor(mj: Mujoco, model: MjModel, scene: CharacterScene, siteIds: readonly number[]) {
    const types = geomTypes(mj);
    // Model arrays are live views into the WebAssembly heap: read them here, keep nothing.
    const type = model.site_type as Int32Array;
    const size = model.site_size as Float64Array;
    const pos = model.site_pos as Float64Array;
    const quat = model.site_quat as Float64Array;
    const body = model.site_bodyid as Int32Array;
    for (const s of siteIds) {
      const geometry = s >= 0 ? shapeGeometry(types, type[s], [size[3 * s] * GROW, size[3 * s + 1] * GROW, size[3 * s + 2] * GROW]) : undefined;
      if (!geometry) {
        this.meshes.push(undefined);
        continue;
      }
      this.geometries.push(geometry);
      const mesh = new THREE.Mesh(geometry, this.material);
      mesh.position.set(pos[3 * s], pos[3 * s + 1], pos[3 * s + 2]);
      mesh.quaternion.set(quat[4 * s + 1], quat[4 * s + 2], quat[4 * s + 3], quat[4 * s]);
      mesh.visible = false;
      mesh.name = `foot light ${s}`;
      scene.bodyGroup(body[s]).add(mesh);
      this.meshes.push(mesh);
    }
  }

  /** Lights foot `f` while `touching`. */
  set(f: number, touching: boolean): void {
    const mesh = this.meshes[f];
    if (mesh) mesh.visible = touching;
  }

  clear(): void {
    for (const mesh of this.meshes) if (mesh) mesh.visible = false;
  }

  /** Frees the geometries and the material (the scene drops the meshes). A second call does nothing. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    for (const g of this.geometries) g.dispose();
    this.material.dispose();
    for (const mesh of this.meshes) mesh?.removeFromParent();
  }
}
