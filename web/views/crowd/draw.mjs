// The crowd drawn as skinned characters with GPU instancing: every adapted agent's pose on every
// frame sits in one float texture (pose-pack.mjs layout, a block of rows per agent, uploaded once
// when the agent arrives), and each level of detail is one instanced draw call per mesh whose
// vertex shader skins from it (crowd-material.mjs). Per frame the page sets the frame uniform and
// re-sorts the agents into near (the content's mesh) and far (a capsule body of few segments).
import * as THREE from 'three';
import { capsuleBody } from './capsule-body.mjs';
import { bindTexture, crowdMaterial } from './crowd-material.mjs';
import { agentFrame, unitRandom } from './layout.mjs';
import { FLOATS_PER_BONE, TEXELS_PER_BONE, poseAt } from './pose-pack.mjs';

export const NEAR_AGENTS = 24; // at most this many agents get the full mesh…
const NEAR_HEIGHTS = 20; // … and only within this many figure heights of the camera
const MAX_TEXELS = 16 * 2 ** 20; // 256 MB of bone texture at most: longer clips store every n-th frame
const NEAR_DETAIL = 12, FAR_DETAIL = 4; // capsule segments round
const FAR_MIN_BONE = 0.06; // × figure height: shorter bones (fingers, toe ends) have no far capsule

const agentColour = (i) => new THREE.Color().setHSL(0.55 + 0.3 * unitRandom(7, i, 0), 0.35, 0.55 + 0.15 * unitRandom(7, i, 1));

/** How the agents' frames fit the texture: { stride, stored, width, rows } or null when they cannot. */
export function poseLayout(capacity, frames, joints, maxSize) {
  for (let stride = 1; stride <= frames; ++stride) {
    const stored = Math.floor((frames - 1) / stride) + 1, texels = stored * joints * TEXELS_PER_BONE;
    const rows = Math.ceil(texels / maxSize);
    if (capacity * rows <= maxSize && capacity * rows * Math.ceil(texels / rows) <= MAX_TEXELS) return { stride, stored, width: Math.ceil(texels / rows), rows };
  }
  return null;
}

/** A mesh of the content (wasm/js/core.mjs asset.mesh) as a geometry with float skin attributes. */
function meshGeometry(m) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(m.positions, 3));
  g.setIndex(new THREE.BufferAttribute(m.indices, 1));
  if (m.normals) g.setAttribute('normal', new THREE.BufferAttribute(m.normals, 3));
  else g.computeVertexNormals();
  g.setAttribute('skinIndex', new THREE.BufferAttribute(Float32Array.from(m.skinJoints), 4));
  g.setAttribute('skinWeight', new THREE.BufferAttribute(Float32Array.from(m.skinWeights), 4));
  return g;
}

export class CrowdDrawing {
  /**
   * scene, renderer: three's; skeleton: { parents, names, frames, figureHeight, rest: Float32Array
   * #J*8 (a packed pose of the clip, for the capsule bodies), meshes: the content's skinned meshes
   * (asset.mesh(i) with skinJoints, skinWeights, inverseBind) }; capacity: agents.
   */
  constructor(scene, renderer, { parents, names, frames, figureHeight, rest, meshes }, capacity) {
    this.scene = scene;
    this.renderer = renderer;
    this.parents = parents;
    this.frames = frames;
    this.size = figureHeight > 0 ? figureHeight : 1.75;
    this.capacity = capacity;
    const J = parents.length;
    this.layout = poseLayout(capacity, frames, J, renderer.capabilities.maxTextureSize);
    if (!this.layout) throw new Error(`${capacity} agents × ${frames} frames × ${J} joints do not fit the GPU's textures`);
    const { width, rows, stored, stride } = this.layout;
    this.poses = new Array(capacity).fill(null); // Float32Array #frames*#J*8 per agent (pose-pack.mjs)
    this.offsets = new Int32Array(capacity);
    this.near = []; // agent indices drawn with the full mesh
    this.far = [];
    this.solo = -1; // tests: ≥ 0 draws that agent alone, with the full mesh
    this.colours = Array.from({ length: capacity }, (_, i) => agentColour(i));

    this.poseTexture = new THREE.DataTexture(null, width, rows * capacity, THREE.RGBAFormat, THREE.FloatType);
    this.poseTexture.source.dataReady = false; // allocated on the GPU, filled agent by agent
    this.poseTexture.needsUpdate = true;
    this.uniforms = {
      crowdPose: { value: this.poseTexture }, crowdFrame: { value: 0 }, crowdLoop: { value: 1 }, crowdFrames: { value: frames },
      crowdJoints: { value: J }, crowdWidth: { value: width }, crowdRows: { value: rows }, crowdStored: { value: stored }, crowdStride: { value: stride },
    };
    const restPose = { p: (j) => [0, 1, 2].map((k) => rest[j * FLOATS_PER_BONE + k]), q: (j) => [4, 5, 6, 7].map((k) => rest[j * FLOATS_PER_BONE + k]) };
    const body = (detail, minBone) => capsuleBody({ rest: restPose, parents, names, height: this.size, detail, minBone });
    const nearParts = meshes.length ? meshes.map((m) => ({ geometry: meshGeometry(m), inverseBind: m.inverseBind })) : [{ geometry: body(NEAR_DETAIL, 0.01), inverseBind: null }];
    this.group = new THREE.Group();
    this.group.name = 'crowd';
    this.group.userData.drawing = this; // the browser tests' way in (solo, cpuSkin)
    this.nearMeshes = nearParts.map((p) => this.#instanced(p.geometry, p.inverseBind, 'crowd near', true));
    this.farMeshes = [this.#instanced(body(FAR_DETAIL, FAR_MIN_BONE), null, 'crowd far', false)];
    scene.add(this.group);
  }

  #instanced(base, inverseBind, name, blend) {
    const g = new THREE.InstancedBufferGeometry();
    g.index = base.index;
    for (const k of ['position', 'normal', 'skinIndex', 'skinWeight']) g.setAttribute(k, base.attributes[k]);
    for (const [k, n] of [['agentSlot', 1], ['agentOffset', 1], ['agentColour', 3]])
      g.setAttribute(k, new THREE.InstancedBufferAttribute(new Float32Array(this.capacity * n), n).setUsage(THREE.DynamicDrawUsage));
    g.instanceCount = 0;
    const bind = bindTexture(inverseBind, this.parents.length);
    const mesh = new THREE.Mesh(g, crowdMaterial(this.uniforms, bind, { rigid: !inverseBind, blend }));
    mesh.userData.bind = bind;
    mesh.name = name;
    mesh.frustumCulled = false; // the instances are placed by the shader
    this.group.add(mesh);
    return mesh;
  }

  /** Agent `index` is adapted: its packed pose (#frames*#J*8) and start offset. Uploads its rows. */
  setAgent(index, pose, offset) {
    const J = this.parents.length, { width, rows, stored, stride } = this.layout;
    const block = new Float32Array(width * rows * 4);
    for (let k = 0; k < stored; ++k) block.set(pose.subarray(k * stride * J * FLOATS_PER_BONE, (k * stride + 1) * J * FLOATS_PER_BONE), k * J * FLOATS_PER_BONE);
    const source = new THREE.DataTexture(block, width, rows, THREE.RGBAFormat, THREE.FloatType);
    this.renderer.copyTextureToTexture(source, this.poseTexture, null, new THREE.Vector2(0, index * rows));
    this.poses[index] = pose;
    this.offsets[index] = offset;
    this.listed = null; // the level of detail lists are rewritten on the next update
  }

  /** Whether `crosses(box)` holds for the xz bounds of agent i's joints on some frame, padded by margin. */
  pathCrosses(i, crosses, margin) {
    const p = this.poses[i], J = this.parents.length;
    if (!p) return false;
    for (let f = 0; f < this.frames; ++f) {
      let x0 = Infinity, x1 = -Infinity, z0 = Infinity, z1 = -Infinity;
      for (let k = f * J * FLOATS_PER_BONE, end = k + J * FLOATS_PER_BONE; k < end; k += FLOATS_PER_BONE) {
        x0 = Math.min(x0, p[k]); x1 = Math.max(x1, p[k]);
        z0 = Math.min(z0, p[k + 2]); z1 = Math.max(z1, p[k + 2]);
      }
      if (crosses({ x0: x0 - margin, x1: x1 + margin, z0: z0 - margin, z1: z1 + margin })) return true;
    }
    return false;
  }

  has(index) {
    return !!this.poses[index];
  }

  get agentCount() {
    return this.poses.reduce((n, p) => n + (p ? 1 : 0), 0);
  }

  /** World position of joint j of agent i at clip frame f (integer), or null. */
  joint(i, f, j) {
    const p = this.poses[i], J = this.parents.length;
    if (!p || !(j >= 0 && j < J && f >= 0 && f < this.frames)) return null;
    const k = (f * J + j) * FLOATS_PER_BONE;
    return [p[k], p[k + 1], p[k + 2]];
  }

  /** Draw calls the crowd makes: one per mesh with instances. */
  get drawCalls() {
    return [...this.nearMeshes, ...this.farMeshes].filter((m) => m.geometry.instanceCount > 0).length;
  }

  #fill(meshes, list) {
    for (const mesh of meshes) {
      const g = mesh.geometry, slot = g.attributes.agentSlot, offset = g.attributes.agentOffset, colour = g.attributes.agentColour;
      list.forEach((i, k) => {
        slot.array[k] = i;
        offset.array[k] = this.offsets[i];
        this.colours[i].toArray(colour.array, k * 3);
      });
      for (const a of [slot, offset, colour]) {
        a.clearUpdateRanges();
        a.addUpdateRange(0, list.length * a.itemSize);
        a.needsUpdate = true;
      }
      g.instanceCount = list.length;
    }
  }

  /**
   * Poses every adapted agent at timeline frame `frame` (each shifted by its offset: the shader
   * does it) and picks the level of detail from the camera. Returns { near, far } agent counts.
   */
  update(camera, frame, loop) {
    this.uniforms.crowdFrame.value = frame;
    this.uniforms.crowdLoop.value = loop ? 1 : 0;
    const J = this.parents.length, c = camera.position, reach2 = (NEAR_HEIGHTS * this.size) ** 2;
    const ready = [], distance = new Float32Array(this.capacity);
    for (let i = 0; i < this.capacity; ++i) {
      const p = this.poses[i];
      if (!p) continue;
      const k = Math.floor(agentFrame(frame, this.offsets[i], this.frames, loop)) * J * FLOATS_PER_BONE;
      distance[i] = (p[k] - c.x) ** 2 + (p[k + 1] - c.y) ** 2 + (p[k + 2] - c.z) ** 2;
      ready.push(i);
    }
    let near = this.solo >= 0 ? [this.solo].filter((i) => this.poses[i]) : ready.filter((i) => distance[i] <= reach2).sort((x, y) => distance[x] - distance[y]).slice(0, NEAR_AGENTS);
    near = near.sort((x, y) => x - y);
    const isNear = new Set(near);
    const far = this.solo >= 0 ? [] : ready.filter((i) => !isNear.has(i));
    const key = near.join(',') + '|' + far.length;
    if (key !== this.listed) {
      this.#fill(this.nearMeshes, near);
      this.#fill(this.farMeshes, far);
      this.listed = key;
    }
    this.near = near;
    this.far = far;
    return { near: near.length, far: far.length };
  }

  /**
   * Agent i's first full mesh skinned on the CPU at timeline frame `frame`, world positions
   * (#V*3): the same blend as the shader (pose-pack.mjs poseAt), for the browser tests to compare.
   */
  cpuSkin(i, frame, loop) {
    const pose = this.poses[i], g = this.nearMeshes[0].geometry, J = this.parents.length;
    const f = agentFrame(frame, this.offsets[i], this.frames, loop);
    const { stride, stored } = this.layout;
    const s = f / stride, k0 = Math.min(Math.floor(s), stored - 1), k1 = Math.min(k0 + 1, stored - 1);
    const bind = this.nearMeshes[0].userData.bind.image.data;
    const bones = Array.from({ length: J }, (_, j) => {
      const a = poseAt(pose, J, this.frames, k0 * stride, j), b = poseAt(pose, J, this.frames, k1 * stride, j), t = s - Math.floor(s);
      const q0 = new THREE.Quaternion(...a.q), q1 = new THREE.Quaternion(...b.q);
      const q = q0.dot(q1) < 0 ? new THREE.Quaternion(-q1.x, -q1.y, -q1.z, -q1.w) : q1;
      const qt = new THREE.Quaternion(q0.x + (q.x - q0.x) * t, q0.y + (q.y - q0.y) * t, q0.z + (q.z - q0.z) * t, q0.w + (q.w - q0.w) * t).normalize();
      const p = new THREE.Vector3(...a.p).lerp(new THREE.Vector3(...b.p), t);
      return new THREE.Matrix4().compose(p, qt, new THREE.Vector3(1, 1, 1)).multiply(new THREE.Matrix4().fromArray(bind, j * 16));
    });
    const pos = g.attributes.position, si = g.attributes.skinIndex, sw = g.attributes.skinWeight;
    const out = new Float32Array(pos.count * 3), v = new THREE.Vector3(), sum = new THREE.Vector3(), part = new THREE.Vector3();
    for (let n = 0; n < pos.count; ++n) {
      v.fromBufferAttribute(pos, n);
      sum.set(0, 0, 0);
      for (let k = 0; k < 4; ++k) {
        const w = sw.array[n * 4 + k];
        if (w > 0) sum.addScaledVector(part.copy(v).applyMatrix4(bones[Math.round(si.array[n * 4 + k])]), w);
      }
      sum.toArray(out, n * 3);
    }
    return out;
  }

  set visible(v) {
    this.group.visible = v;
  }

  dispose() {
    this.scene.remove(this.group);
    for (const mesh of [...this.nearMeshes, ...this.farMeshes]) {
      mesh.geometry.dispose();
      mesh.material.dispose();
      mesh.userData.bind.dispose();
    }
    this.poseTexture.dispose();
  }
}
