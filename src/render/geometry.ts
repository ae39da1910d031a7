/**
 * three.js geometries for MuJoCo geom and site shapes, in MuJoCo's local frame. Types are
 * read from the module's own `mjtGeom` enum, never literal numbers.
 */
import * as THREE from 'three';
import type { MjModel, Mujoco } from '../../wasm/mujoco.ts';

/** An infinite MuJoCo plane (size 0) is drawn this many metres from its centre each way. */
const INFINITE_PLANE_HALF_EXTENT = 25;

/** MuJoCo's viewers hide geom groups 3 and above by default; so do the scene and the export. */
const FIRST_HIDDEN_GROUP = 3;

/** A model's geoms, read once: the arrays are live views into the WebAssembly heap, so keep them only while drawing. */
export interface GeomArrays {
  count: number;
  type: Int32Array;
  size: Float64Array;
  pos: Float64Array;
  quat: Float64Array;
  bodyId: Int32Array;
  group: Int32Array;
  /** Colour per geom (4 each), its material's where it has one: a copy, safe to keep. */
  rgba: Float32Array;
}

export function readGeoms(model: MjModel): GeomArrays {
  const rgba = Float32Array.from(model.geom_rgba as Float32Array);
  if (model.nmat > 0) {
    const matId = model.geom_matid as Int32Array;
    const matRgba = model.mat_rgba as Float32Array;
    for (let g = 0; g < model.ngeom; g++) if (matId[g] >= 0) rgba.set(matRgba.subarray(4 * matId[g], 4 * matId[g] + 4), 4 * g);
  }
  return {
    count: model.ngeom,
    type: model.geom_type as Int32Array,
    size: model.geom_size as Float64Array,
    pos: model.geom_pos as Float64Array,
    quat: model.geom_quat as Float64Array,
    bodyId: model.geom_bodyid as Int32Array,
    group: model.geom_group as Int32Array,
    rgba,
  };
}

/** Whether geom `g` is drawn: not in a hidden group, not fully transparent. */
export function isVisibleGeom(geoms: GeomArrays, g: number): boolean {
  return geoms.group[g] < FIRST_HIDDEN_GROUP && geoms.rgba[4 * g + 3] !== 0;
}

/** Geom types this module can draw, read once from a loaded module. */
export interface GeomTypes {
  plane: number;
  sphere: number;
  capsule: number;
  box: number;
  cylinder: number;
  ellipsoid: number;
}

export function geomTypes(mj: Mujoco): GeomTypes {
  const g = mj.mjtGeom;
  return {
    plane: g.mjGEOM_PLANE.value,
    sphere: g.mjGEOM_SPHERE.value,
    capsule: g.mjGEOM_CAPSULE.value,
    box: g.mjGEOM_BOX.value,
    cylinder: g.mjGEOM_CYLINDER.value,
    ellipsoid: g.mjGEOM_ELLIPSOID.value,
  };
}

/**
 * The geometry of a shape of MuJoCo type `type` and size `s`, or undefined for types not drawn
 * (mesh, height field, SDF). MuJoCo's capsules and cylinders run along local z (size = radius,
 * half-length); three.js's run along y, hence the quarter turn about x. The caller owns it.
 */
export function shapeGeometry(t: GeomTypes, type: number, [s0, s1, s2]: readonly [number, number, number]): THREE.BufferGeometry | undefined {
  if (type === t.plane) {
    const hx = s0 > 0 ? s0 : INFINITE_PLANE_HALF_EXTENT;
    const hy = s1 > 0 ? s1 : INFINITE_PLANE_HALF_EXTENT;
    return new THREE.PlaneGeometry(2 * hx, 2 * hy);
  }
  if (type === t.sphere) return new THREE.SphereGeometry(s0, 32, 16);
  if (type === t.ellipsoid) return new THREE.SphereGeometry(1, 32, 16).scale(s0, s1, s2);
  if (type === t.capsule) return new THREE.CapsuleGeometry(s0, 2 * s1, 8, 24).rotateX(Math.PI / 2);
  if (type === t.cylinder) return new THREE.CylinderGeometry(s0, s0, 2 * s1, 32).rotateX(Math.PI / 2);
  if (type === t.box) return new THREE.BoxGeometry(2 * s0, 2 * s1, 2 * s2);
  return undefined;
}
