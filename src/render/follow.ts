/**
 * A follow camera on top of orbit controls: it moves the camera and the point orbited by the
 * character's (smoothed) horizontal displacement, so the user's chosen angle and distance are
 * kept while the character walks away. Height is not followed: hopping would shake the view.
 */
import * as THREE from 'three';

/** Time constant of the smoothing (s): short enough to keep up, long enough to hide hops. */
const SMOOTHING_SECONDS = 0.35;

/**
 * A jump farther than this (m) from the point followed is a cut, not motion: an episode that
 * starts over, or another genome. It is taken at once; smoothed, the view swung back for half a
 * second with the character at its edge. (At 3 m/s the smoothing lags 1.05 m behind.)
 */
export const CUT_METRES = 1.5;

export interface Orbit {
  target: THREE.Vector3;
  update(): unknown;
}

export class FollowCamera {
  enabled = true;
  private readonly focus = new THREE.Vector2();
  private started = false;

  constructor(
    private readonly camera: THREE.Camera,
    private readonly orbit: Orbit,
  ) {}

  /** The point followed now, smoothed (x, y). */
  get point(): THREE.Vector2 {
    return this.focus;
  }

  /** Follows (x, y), `dt` seconds after the previous call; the first call only takes the point. */
  update(x: number, y: number, dt: number): void {
    if (!this.started) {
      this.focus.set(x, y);
      this.started = true;
      return;
    }
    const cut = Math.hypot(x - this.focus.x, y - this.focus.y) > CUT_METRES;
    const k = cut ? 1 : 1 - Math.exp(-Math.max(0, dt) / SMOOTHING_SECONDS);
    const dx = (x - this.focus.x) * k;
    const dy = (y - this.focus.y) * k;
    this.focus.x += dx;
    this.focus.y += dy;
    if (!this.enabled) return;
    this.camera.position.x += dx;
    this.camera.position.y += dy;
    this.orbit.target.x += dx;
    this.orbit.target.y += dy;
  }
}
