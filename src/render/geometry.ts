/**
 * three.js geometries for MuJoCo geom and site shapes, in MuJoCo's local frame. Types are
 * read from the module's own `mjtGeom` enum, never literal numbers.
 */
import * as THREE from 'three';
import type { Mujoco } from '../../wasm/mujoco.ts';

/** An infinite MuJoCo plane (size 0) is drawn this many metres from its centre each way. */
const INFINITE_PLANE_HALF_EXTENT = 25;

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
