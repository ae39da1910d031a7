import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { placeForVr } from '../../src/render/vr.ts';

describe('the VR placement', () => {
  it('stands MuJoCo’s z-up world upright in WebXR’s y-up space, the point followed 2 m ahead on the floor', () => {
    const scene = new THREE.Scene();
    const head = new THREE.Object3D();
    head.position.set(3, -1, 1.2); // 1.2 m above the floor at (3, −1)
    scene.add(head);
    placeForVr(scene, true, 3, -1);
    scene.updateMatrixWorld(true);
    const p = head.getWorldPosition(new THREE.Vector3());
    expect([p.x, p.y, p.z].map((v) => Number(v.toFixed(9)) + 0)).toEqual([0, 1.2, -2]);
    placeForVr(scene, false, 3, -1);
    scene.updateMatrixWorld(true);
    expect(head.getWorldPosition(new THREE.Vector3()).toArray()).toEqual([3, -1, 1.2]);
  });
});
