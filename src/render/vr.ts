/**
 * The paper's head-mounted display, through WebXR as three.js offers it (`VRButton`): the
 * button is added only where the browser says it can run an immersive VR session, so it never
 * shows a "VR not supported" notice. While presenting, `placeForVr` turns MuJoCo's z-up world
 * into WebXR's y-up one and keeps the character two metres in front of the viewer.
 */
import * as THREE from 'three';
import { VRButton } from 'three/examples/jsm/webxr/VRButton.js';

/** Where the character stands in front of the viewer in VR (m, along −z of the reference space). */
const VR_DISTANCE = 2;

/** True where `navigator.xr` offers immersive VR; false without WebXR or when asking fails. */
export async function vrSupported(): Promise<boolean> {
  const xr = (navigator as Navigator & { xr?: { isSessionSupported(mode: string): Promise<boolean> } }).xr;
  if (!xr) return false;
  try {
    return await xr.isSessionSupported('immersive-vr');
  } catch {
    return false;
  }
}

/**
 * Adds three.js's "Enter VR" button to `parent` where VR is supported; returns it, or undefined.
 * `parent[data-vr]` then says which it was (for tests: the answer comes asynchronously).
 */
export async function addVrButton(renderer: THREE.WebGLRenderer, parent: HTMLElement): Promise<HTMLElement | undefined> {
  const supported = await vrSupported();
  parent.dataset.vr = supported ? 'supported' : 'unsupported';
  if (!supported) return undefined;
  renderer.xr.enabled = true;
  const button = VRButton.createButton(renderer);
  parent.append(button);
  return button;
}

/**
 * Poses the scene for the headset (z-up → y-up, the point (x, y) on the floor `VR_DISTANCE` ahead),
 * or back to MuJoCo's frame when not presenting.
 */
export function placeForVr(scene: THREE.Object3D, presenting: boolean, x: number, y: number): void {
  if (presenting) {
    // Rotating −90° about x sends (x, y, z) to (x, z, −y): the floor z = 0 becomes y = 0.
    scene.rotation.set(-Math.PI / 2, 0, 0);
    scene.position.set(-x, 0, y - VR_DISTANCE);
  } else if (scene.rotation.x !== 0 || scene.position.lengthSq() !== 0) {
    scene.rotation.set(0, 0, 0);
    scene.position.set(0, 0, 0);
  }
}
