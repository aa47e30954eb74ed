// A body of capsules generated from a skeleton, for content with no skinned mesh (a bare BVH) and
// as the crowd's far level of detail: one capsule per bone from its joint to its child, a sphere
// on the head. Each capsule is built in its parent joint's frame and skinned to that joint with
// weight 1 and an identity inverse bind, so the crowd's shader poses it as it poses a mesh.
import * as THREE from 'three';
import { mergeGeometries } from 'three/addons/utils/BufferGeometryUtils.js';

/**
 * rest: { p(j) → [x, y, z], q(j) → [x, y, z, w] } world position and rotation of each joint in one
 * pose; parents: #J; names: #J; height: the figure's; detail: radial segments (≥ 3); minBone:
 * bones shorter than this fraction of the height get no capsule.
 * Returns a BufferGeometry with position, normal, index, skinIndex, skinWeight (vec4 each).
 */
export function capsuleBody({ rest, parents, names, height, detail, minBone = 0.01 }) {
  const parts = [];
  const hasChild = new Set(parents.filter((p) => p >= 0));
  const yAxis = new THREE.Vector3(0, 1, 0);
  const add = (geometry, joint) => {
    const n = geometry.attributes.position.count;
    const index = new Float32Array(n * 4), weight = new Float32Array(n * 4);
    for (let i = 0; i < n; ++i) {
      index[i * 4] = joint;
      weight[i * 4] = 1;
    }
    geometry.deleteAttribute('uv');
    geometry.setAttribute('skinIndex', new THREE.BufferAttribute(index, 4));
    geometry.setAttribute('skinWeight', new THREE.BufferAttribute(weight, 4));
    parts.push(geometry);
  };
  const local = (j, world) => {
    const inverse = new THREE.Quaternion(...rest.q(j)).invert();
    return new THREE.Vector3(...world).sub(new THREE.Vector3(...rest.p(j))).applyQuaternion(inverse);
  };
  parents.forEach((p, j) => {
    if (p < 0) return;
    const d = local(p, rest.p(j));
    const length = d.length();
    if (length < minBone * height) return;
    const radius = THREE.MathUtils.clamp(0.2 * length, 0.022 * height, 0.06 * height);
    const g = new THREE.CapsuleGeometry(radius, Math.max(1e-4, length - radius), Math.max(1, detail >> 2), detail);
    g.translate(0, length / 2, 0);
    g.applyQuaternion(new THREE.Quaternion().setFromUnitVectors(yAxis, d.clone().normalize()));
    add(g, p);
  });
  names.forEach((name, j) => {
    if (hasChild.has(j) || !/head/i.test(name) || parents[j] < 0) return;
    const radius = 0.06 * height;
    const up = local(j, rest.p(j)).sub(local(j, rest.p(parents[j]))).normalize(); // away from the neck
    add(new THREE.SphereGeometry(radius, detail, Math.max(3, detail >> 1)).translate(...up.multiplyScalar(radius * 0.6).toArray()), j);
  });
  if (!parts.length) add(new THREE.SphereGeometry(0.1 * height, detail, Math.max(3, detail >> 1)), 0); // a skeleton of one joint
  const merged = mergeGeometries(parts);
  for (const g of parts) g.dispose();
  return merged;
}
