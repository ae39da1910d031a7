/**
 * glTF 2.0 binary (.glb) from a recorded motion, written with glTF Transform.
 *
 * Scene: one node named after the character, turning MuJoCo's z-up into glTF's y-up (a quarter
 * turn about x); under it one node per body, nested as the body tree, whose rest transform is
 * the first frame's pose relative to its parent; under each body one mesh node per drawable
 * geom at its geom_pos/geom_quat. The animation "episode" has a translation and a rotation
 * channel per body node, LINEAR, one key per recorded frame. So the file plays the replay's
 * motion in three.js and Blender with MuJoCo's numbers, unconverted, inside the y-up turn.
 */
import { Document, WebIO, type Accessor, type Buffer, type Material, type Node } from '@gltf-transform/core';
import { Color, SRGBColorSpace } from 'three';
import { uniqueName, type MotionFrames, type MotionModel } from './motion.ts';
import { Z_UP_TO_Y_UP, localPoses, sameHemisphere, type Quat } from './pose.ts';

/** The name of the animation clip. */
export const CLIP_NAME = 'episode';

export async function writeGlb(model: MotionModel, frames: MotionFrames): Promise<Uint8Array> {
  const n = frames.qpos.length;
  if (n === 0) throw new Error('the motion has no frames');
  const doc = new Document();
  doc.getRoot().getAsset().generator = 'evogait';
  const buffer = doc.createBuffer();
  const scene = doc.createScene(model.character);
  const top = doc.createNode(model.character).setRotation(xyzw(Z_UP_TO_Y_UP));
  scene.addChild(top);
  doc.getRoot().setDefaultScene(scene);

  // Body nodes, parents first (MuJoCo orders bodies so), at the first frame's pose.
  const rest = localPoses(model, frames, 0);
  const bodyNodes: Node[] = model.bodies.map((body, b) =>
    doc.createNode(body.name).setTranslation(rest[b].pos).setRotation(xyzw(rest[b].quat)),
  );
  model.bodies.forEach((body, b) => (body.parent < 0 ? top : bodyNodes[body.parent]).addChild(bodyNodes[b]));

  // Names unique over the file: tools that find or retarget nodes by name (Blender renames a copy
  // `head.001`) take the body's node for the body. A geom's node is `<geom or body name>_mesh`.
  const taken = new Set([model.character, ...model.bodies.map((b) => b.name)]);

  const materials = new Map<string, Material>();
  for (const g of model.geoms) {
    const key = g.rgba.join(',');
    let material = materials.get(key);
    if (!material) {
      // MuJoCo's colours are sRGB (as the app draws them); glTF's factors are linear.
      const c = new Color().setRGB(g.rgba[0], g.rgba[1], g.rgba[2], SRGBColorSpace);
      material = doc.createMaterial(`rgba ${key}`).setBaseColorFactor([c.r, c.g, c.b, g.rgba[3]]).setMetallicFactor(0).setRoughnessFactor(0.6);
      if (g.rgba[3] < 1) material.setAlphaMode('BLEND');
      materials.set(key, material);
    }
    const primitive = doc
      .createPrimitive()
      .setAttribute('POSITION', accessor(doc, buffer, g.positions, 'VEC3'))
      .setAttribute('NORMAL', accessor(doc, buffer, g.normals, 'VEC3'))
      .setIndices(accessor(doc, buffer, g.indices, 'SCALAR'))
      .setMaterial(material);
    const name = uniqueName(`${g.name || model.bodies[g.body].name}_mesh`, taken);
    const mesh = doc.createMesh(name).addPrimitive(primitive);
    bodyNodes[g.body].addChild(doc.createNode(name).setMesh(mesh).setTranslation(g.pos).setRotation(xyzw(g.quat)));
  }

  // One key per frame. glTF asks for strictly increasing times, which frame × step gives.
  const times = accessor(doc, buffer, Float32Array.from({ length: n }, (_, f) => f * frames.frameTime), 'SCALAR');
  const translations = model.bodies.map(() => new Float32Array(3 * n));
  const rotations = model.bodies.map(() => new Float32Array(4 * n));
  const previous: (Quat | undefined)[] = model.bodies.map(() => undefined);
  for (let f = 0; f < n; f++) {
    localPoses(model, frames, f).forEach((pose, b) => {
      const q = sameHemisphere(pose.quat, previous[b]);
      previous[b] = q;
      translations[b].set(pose.pos, 3 * f);
      rotations[b].set(xyzw(q), 4 * f);
    });
  }
  const animation = doc.createAnimation(CLIP_NAME);
  animation.setExtras({ frameTime: frames.frameTime, frames: n });
  model.bodies.forEach((_, b) => {
    for (const [path, values, type] of [['translation', translations[b], 'VEC3'], ['rotation', rotations[b], 'VEC4']] as const) {
      const sampler = doc.createAnimationSampler().setInput(times).setOutput(accessor(doc, buffer, values, type)).setInterpolation('LINEAR');
      animation.addSampler(sampler).addChannel(doc.createAnimationChannel().setTargetNode(bodyNodes[b]).setTargetPath(path).setSampler(sampler));
    }
  });
  return new WebIO().writeBinary(doc);
}

function accessor(doc: Document, buffer: Buffer, array: Float32Array | Uint32Array, type: 'SCALAR' | 'VEC3' | 'VEC4'): Accessor {
  return doc.createAccessor().setType(type).setArray(array).setBuffer(buffer);
}

/** glTF orders quaternions (x, y, z, w); MuJoCo (w, x, y, z). */
function xyzw([w, x, y, z]: Quat): [number, number, number, number] {
  return [x, y, z, w];
}
