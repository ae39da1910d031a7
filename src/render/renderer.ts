/**
 * The WebGL renderer settings every `CharacterScene` expects (filtered shadows, sRGB output).
 * The caller owns the canvas and the renderer, and disposes the renderer when the page goes.
 */
import * as THREE from 'three';

export function createRenderer(canvas: HTMLCanvasElement): THREE.WebGLRenderer {
  let renderer: THREE.WebGLRenderer;
  try {
    renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
  } catch (err) {
    // three.js says "Error creating WebGL context.": a reader needs what it means and what to do.
    throw new Error(`This browser cannot draw the 3-D view: WebGL is turned off or unavailable here (${err instanceof Error ? err.message : String(err)}). Turn on hardware acceleration in the browser's settings, or try another browser.`);
  }
  renderer.setPixelRatio(Math.min(globalThis.devicePixelRatio ?? 1, 2));
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFShadowMap;
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  renderer.toneMapping = THREE.ACESFilmicToneMapping;
  return renderer;
}
