import { describe, expect, it } from 'vitest';
import * as THREE from 'three';
import { CUT_METRES, FollowCamera } from '../../src/render/follow.ts';

function follower() {
  const camera = new THREE.PerspectiveCamera();
  camera.position.set(3, -3, 2);
  const orbit = { target: new THREE.Vector3(0, 0, 0.5), update: () => undefined };
  return { camera, orbit, follow: new FollowCamera(camera, orbit) };
}

describe('the follow camera', () => {
  it('follows a walk smoothly, keeping the angle and distance chosen', () => {
    const { camera, orbit, follow } = follower();
    follow.update(0, 0, 0);
    for (let i = 1; i <= 60; i++) follow.update(i / 60, 0, 1 / 60); // 1 m/s for 1 s
    expect(follow.point.x).toBeGreaterThan(0.5);
    expect(follow.point.x).toBeLessThan(0.8); // behind the walker: smoothed
    expect(camera.position.x - orbit.target.x).toBeCloseTo(3, 12);
    expect(camera.position.y - orbit.target.y).toBeCloseTo(-3, 12);
  });

  it('takes a jump back to the start (an episode starting over) at once, not as a swing', () => {
    const { camera, orbit, follow } = follower();
    follow.update(0, 0, 0);
    for (let i = 1; i <= 300; i++) follow.update(i / 60, 0, 1 / 60); // 5 m away
    follow.update(0, 0, 1 / 60);
    expect(follow.point.x).toBe(0);
    expect(orbit.target.x).toBeCloseTo(0, 12);
    expect(camera.position.x).toBeCloseTo(3, 12);
    // A move within the smoothing's lag is motion, followed smoothly.
    follow.update(CUT_METRES * 0.9, 0, 1 / 60);
    expect(follow.point.x).toBeLessThan(0.1);
  });
});
