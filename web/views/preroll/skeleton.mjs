// The rig route's skeleton drawn over the pre-roll mesh (no depth test): bones as lines, joints as
// dots, the picked joint highlighted; pick() finds the joint nearest a click on the canvas.
import * as THREE from 'three';

const BONE = new THREE.Color(0xf2f2f2);
const JOINT = new THREE.Color(0xffd166);
const PICKED = new THREE.Color(0xff3b6b);
const PICK_PIXELS = 14;

export class SkeletonOverlay {
  /** parents: #J parent indices (-1 = root). */
  constructor(parents) {
    this.parents = parents;
    const J = parents.length;
    const bones = parents.filter((p) => p >= 0).length;
    this.lineGeometry = new THREE.BufferGeometry();
    this.lineGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(bones * 6), 3));
    this.pointGeometry = new THREE.BufferGeometry();
    this.pointGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(J * 3), 3));
    this.pointGeometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(J * 3), 3));
    const over = { depthTest: false, depthWrite: false, transparent: true };
    this.lines = new THREE.LineSegments(this.lineGeometry, new THREE.LineBasicMaterial({ color: BONE, ...over }));
    this.points = new THREE.Points(this.pointGeometry, new THREE.PointsMaterial({ size: 9, sizeAttenuation: false, vertexColors: true, ...over }));
    this.object = new THREE.Group();
    this.object.name = 'rig skeleton';
    this.object.add(this.lines, this.points);
    this.object.renderOrder = 10;
    for (const o of [this.lines, this.points]) o.renderOrder = 10;
    this.positions = null;
  }

  /** positions: Float32Array #J*3 (model space); picked: joint index or -1. */
  show(positions, picked) {
    this.positions = positions;
    const line = this.lineGeometry.attributes.position.array;
    let o = 0;
    this.parents.forEach((p, j) => {
      if (p < 0) return;
      line.set(positions.subarray(3 * p, 3 * p + 3), o);
      line.set(positions.subarray(3 * j, 3 * j + 3), o + 3);
      o += 6;
    });
    this.pointGeometry.attributes.position.array.set(positions);
    const colour = this.pointGeometry.attributes.color.array;
    for (let j = 0; j < this.parents.length; j++) (j === picked ? PICKED : JOINT).toArray(colour, 3 * j);
    for (const g of [this.lineGeometry, this.pointGeometry]) {
      for (const a of Object.values(g.attributes)) a.needsUpdate = true;
      g.computeBoundingSphere();
    }
  }

  /** The joint nearest canvas pixel (x, y) within PICK_PIXELS, or -1. */
  pick(camera, width, height, x, y) {
    if (!this.positions) return -1;
    let best = -1;
    let bestDistance = PICK_PIXELS;
    const v = new THREE.Vector3();
    for (let j = 0; j < this.parents.length; j++) {
      v.fromArray(this.positions, 3 * j).project(camera);
      if (v.z > 1) continue; // behind the camera
      const d = Math.hypot(((v.x + 1) / 2) * width - x, ((1 - v.y) / 2) * height - y);
      if (d < bestDistance) [best, bestDistance] = [j, d];
    }
    return best;
  }

  dispose() {
    this.object.removeFromParent();
    for (const g of [this.lineGeometry, this.pointGeometry]) g.dispose();
    this.lines.material.dispose();
    this.points.material.dispose();
  }
}
