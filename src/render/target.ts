/**
 * The target of the fitness: where the head should be now (a dot inside a translucent sphere
 * of radius r, within which d(t) is maximal) with its shadow on the ground, and the path the
 * target follows over the episode, drawn on the ground.
 */
import * as THREE from 'three';

/** Ground marks sit this far above the floor so they do not flicker against it (m). */
const LIFT = 0.003;
/** The dot at the target's centre (m). */
const DOT_RADIUS = 0.025;
const COLOUR = 0x1f6fd6;

export class TargetMarker {
  readonly group = new THREE.Group();
  private readonly dot: THREE.Mesh;
  private readonly sphere: THREE.Mesh;
  private readonly ring: THREE.Mesh;
  private readonly path: THREE.LineSegments;
  private readonly geometries: THREE.BufferGeometry[] = [];
  private readonly materials: THREE.Material[] = [];
  private disposed = false;

  constructor(parent: THREE.Object3D) {
    this.group.name = 'target';
    const solid = this.own(new THREE.MeshStandardMaterial({ color: COLOUR, roughness: 0.4 }));
    const glass = this.own(new THREE.MeshStandardMaterial({ color: COLOUR, transparent: true, opacity: 0.14, depthWrite: false }));
    const mark = this.own(new THREE.MeshBasicMaterial({ color: COLOUR, transparent: true, opacity: 0.35, depthWrite: false, side: THREE.DoubleSide }));
    this.dot = new THREE.Mesh(this.own(new THREE.SphereGeometry(DOT_RADIUS, 16, 8)), solid);
    this.sphere = new THREE.Mesh(this.own(new THREE.SphereGeometry(1, 32, 16)), glass);
    this.ring = new THREE.Mesh(this.own(new THREE.RingGeometry(0.9, 1, 48)), mark);
    this.path = new THREE.LineSegments(new THREE.BufferGeometry(), this.own(new THREE.LineBasicMaterial({ color: COLOUR })));
    this.path.position.z = LIFT;
    this.path.frustumCulled = false; // its bounds change with every path
    this.group.add(this.dot, this.sphere, this.ring, this.path);
    parent.add(this.group);
  }

  /** The radius r (m); 0 hides the sphere and the ring. */
  setRadius(r: number): void {
    const shown = r > 0;
    this.sphere.visible = this.ring.visible = shown;
    if (shown) {
      this.sphere.scale.setScalar(r);
      this.ring.scale.setScalar(r);
    }
  }

  /**
   * The path on the ground, as (x, y) pairs in order. Drawn as short segments: SwiftShader
   * drops a whole line that crosses the camera's near plane.
   */
  setPath(xy: ArrayLike<number>): void {
    const points: number[] = [];
    for (let i = 2; i + 1 < xy.length; i += 2) points.push(xy[i - 2], xy[i - 1], 0, xy[i], xy[i + 1], 0);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
    this.path.geometry.dispose();
    this.path.geometry = geometry;
  }

  /** Moves the target to (x, y, z). */
  update(x: number, y: number, z: number): void {
    this.dot.position.set(x, y, z);
    this.sphere.position.set(x, y, z);
    this.ring.position.set(x, y, LIFT);
  }

  set visible(v: boolean) {
    this.group.visible = v;
  }

  /** Frees what it made and leaves its parent. A second call does nothing. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    for (const g of this.geometries) g.dispose();
    for (const m of this.materials) m.dispose();
    this.path.geometry.dispose();
    this.group.removeFromParent();
  }

  private own<T extends THREE.BufferGeometry | THREE.Material>(resource: T): T {
    if (resource instanceof THREE.Material) this.materials.push(resource);
    else this.geometries.push(resource);
    return resource;
  }
}
