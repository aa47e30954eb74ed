// The crowd drawn with two instanced meshes, so 1,000 agents cost two draw calls: the agents
// nearest the camera as bone capsules (one instance per bone, from the adapted joints), all the
// others as a box the height of their pose (one instance per agent). Poses are the workers'
// world-space joints, interpolated between frames; nothing is skinned or solved here.
import * as THREE from 'three';
import { agentFrame, unitRandom } from './layout.mjs';

export const NEAR_AGENTS = 40; // at most this many agents get bones…
const NEAR_HEIGHTS = 20; // … and only within this many figure heights of the camera
const BONE_RADIUS = 0.028; // × figure height
const BOX_WIDTH = 0.26, BOX_DEPTH = 0.16; // × figure height

const agentColour = (i) => new THREE.Color().setHSL(0.55 + 0.3 * unitRandom(7, i, 0), 0.35, 0.55 + 0.15 * unitRandom(7, i, 1));

export class CrowdDrawing {
  /**
   * scene: the THREE scene; skeleton: { parents: #J, frames, figureHeight }; capacity: agents.
   */
  constructor(scene, { parents, frames, figureHeight }, capacity) {
    this.scene = scene;
    this.parents = parents;
    this.frames = frames;
    this.size = figureHeight > 0 ? figureHeight : 1.75;
    this.bones = [];
    parents.forEach((p, j) => p >= 0 && this.bones.push([p, j]));
    this.capacity = capacity;
    this.joints = new Array(capacity).fill(null); // Float32Array #frames*#J*3 world, per agent
    this.yaw = new Float32Array(capacity);
    this.offsets = new Int32Array(capacity);
    this.near = []; // agent indices drawn with bones

    const material = new THREE.MeshLambertMaterial(); // cheap to shade: a thousand figures, no close-ups
    const box = new THREE.BoxGeometry(1, 1, 1).translate(0, 0.5, 0);
    this.far = new THREE.InstancedMesh(box, material, capacity);
    const bone = new THREE.CylinderGeometry(1, 1, 1, 6, 1).translate(0, 0.5, 0);
    this.boneMesh = new THREE.InstancedMesh(bone, material.clone(), Math.max(1, NEAR_AGENTS * this.bones.length));
    for (const m of [this.far, this.boneMesh]) {
      m.frustumCulled = false; // the instances move every frame; one bounding sphere would go stale
      m.count = 0;
      m.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
    }
    this.far.name = 'crowd impostors';
    this.boneMesh.name = 'crowd bones';
    this.group = new THREE.Group();
    this.group.name = 'crowd';
    this.group.add(this.far, this.boneMesh);
    scene.add(this.group);
    this.colours = Array.from({ length: capacity }, (_, i) => agentColour(i));
  }

  /** Agent `index` is adapted: its world joints, and its yaw (radians, for the box) and start offset. */
  setAgent(index, joints, yaw, offset) {
    this.joints[index] = joints;
    this.yaw[index] = yaw;
    this.offsets[index] = offset;
  }

  get agentCount() {
    return this.joints.reduce((n, j) => n + (j ? 1 : 0), 0);
  }

  /** Joint j of agent a at fractional frame f, into v. */
  #joint(a, f, j, v) {
    const p = this.joints[a], J = this.parents.length;
    const f0 = Math.floor(f), f1 = Math.min(this.frames - 1, f0 + 1), t = f - f0;
    const i0 = (f0 * J + j) * 3, i1 = (f1 * J + j) * 3;
    return v.set(p[i0] + (p[i1] - p[i0]) * t, p[i0 + 1] + (p[i1 + 1] - p[i0 + 1]) * t, p[i0 + 2] + (p[i1 + 2] - p[i0 + 2]) * t);
  }

  /**
   * Poses every adapted agent at timeline frame `frame` (each shifted by its offset) and picks the
   * level of detail from the camera. Returns { near, far } agent counts.
   */
  update(camera, frame, loop) {
    const a = new THREE.Vector3(), b = new THREE.Vector3(), q = new THREE.Quaternion(), s = new THREE.Vector3(), m = new THREE.Matrix4();
    const up = new THREE.Vector3(0, 1, 0), dir = new THREE.Vector3();
    const ready = [];
    const frameOf = new Float32Array(this.capacity);
    const distance = new Float32Array(this.capacity);
    for (let i = 0; i < this.capacity; ++i) {
      if (!this.joints[i]) continue;
      frameOf[i] = agentFrame(frame, this.offsets[i], this.frames, loop);
      distance[i] = this.#joint(i, frameOf[i], 0, a).distanceTo(camera.position);
      ready.push(i);
    }
    const reach = NEAR_HEIGHTS * this.size;
    const near = ready.filter((i) => distance[i] <= reach).sort((x, y) => distance[x] - distance[y]).slice(0, NEAR_AGENTS);
    const isNear = new Set(near);
    const J = this.parents.length;
    let k = 0;
    for (const i of ready) {
      if (isNear.has(i)) continue;
      let y0 = Infinity, y1 = -Infinity;
      for (let j = 0; j < J; ++j) {
        const y = this.#joint(i, frameOf[i], j, b).y;
        y0 = Math.min(y0, y);
        y1 = Math.max(y1, y);
      }
      this.#joint(i, frameOf[i], 0, a);
      q.setFromAxisAngle(up, this.yaw[i]);
      m.compose(a.setY(y0), q, s.set(BOX_WIDTH * this.size, Math.max(0.05, y1 - y0), BOX_DEPTH * this.size));
      this.far.setMatrixAt(k, m);
      this.far.setColorAt(k++, this.colours[i]);
    }
    this.far.count = k;
    k = 0;
    const r = BONE_RADIUS * this.size;
    for (const i of near)
      for (const [p, j] of this.bones) {
        this.#joint(i, frameOf[i], p, a);
        this.#joint(i, frameOf[i], j, b);
        const length = dir.subVectors(b, a).length();
        q.setFromUnitVectors(up, length > 1e-6 ? dir.divideScalar(length) : up);
        m.compose(a, q, s.set(r, Math.max(length, 1e-4), r));
        this.boneMesh.setMatrixAt(k, m);
        this.boneMesh.setColorAt(k++, this.colours[i]);
      }
    this.boneMesh.count = k;
    for (const mesh of [this.far, this.boneMesh]) {
      mesh.instanceMatrix.needsUpdate = true;
      if (mesh.instanceColor) mesh.instanceColor.needsUpdate = true;
    }
    this.near = near;
    return { near: near.length, far: this.far.count };
  }

  set visible(v) {
    this.group.visible = v;
  }

  dispose() {
    this.scene.remove(this.group);
    for (const mesh of [this.far, this.boneMesh]) {
      mesh.geometry.dispose();
      mesh.material.dispose();
      mesh.dispose();
    }
  }
}
