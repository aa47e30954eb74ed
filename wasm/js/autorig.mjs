// The auto-rig pre-roll route (seed section 5.2) over the core: Skeleton Rest from a
// rest-pose mesh, Skeleton Pose from a posed mesh of the same topology, the pose tools
// (Interpolate, Replace, Fix), bone-heat weights, linear / dual-quaternion Mesh Deform, GLB.
// Poses are Float32Array #J*10 local transforms (translation xyz, quaternion xyzw, scale xyz),
// as Asset.restLocal().
import { failure, guarded } from './core.mjs';

const JOINT_FLOATS = 10;

/** Guards a call into the module: an abort becomes an error value, never a throw. */

/**
 * The mesh the rig is built from: one mesh by index or name, or 'auto' — the largest mesh, or
 * all meshes merged when none holds half of the triangles (a character made of parts).
 * → { ok, positions, indices, name, parts: [{ name, first, count }] } or failure.
 */
export function riggableMesh(asset, which = 'auto') {
  const meshes = asset.info.meshes;
  if (!meshes.length) return failure('the file holds no mesh to rig');
  let picked;
  if (which === 'auto') {
    const total = meshes.reduce((s, m) => s + m.triangles, 0);
    const largest = meshes.reduce((b, m, i) => (m.triangles > meshes[b].triangles ? i : b), 0);
    picked = meshes[largest].triangles * 2 >= total ? [largest] : meshes.map((_, i) => i);
  } else {
    const i = typeof which === 'number' ? which : meshes.findIndex((m) => m.name === which);
    if (!(i >= 0 && i < meshes.length))
      return failure(`no mesh '${which}' (the file has ${meshes.map((m) => m.name || '(unnamed)').join(', ')})`);
    picked = [i];
  }
  const parts = picked.map((i) => asset.mesh(i));
  const nv = parts.reduce((s, m) => s + m.positions.length / 3, 0);
  const ni = parts.reduce((s, m) => s + m.indices.length, 0);
  const positions = new Float32Array(nv * 3);
  const indices = new Uint32Array(ni);
  let v = 0;
  let f = 0;
  const layout = [];
  for (const m of parts) {
    positions.set(m.positions, v * 3);
    for (let k = 0; k < m.indices.length; k++) indices[f + k] = m.indices[k] + v;
    layout.push({ name: m.name, first: v, count: m.positions.length / 3 });
    v += m.positions.length / 3;
    f += m.indices.length;
  }
  return { ok: true, positions, indices, name: parts.map((m) => m.name).join('+'), parts: layout, meshIndices: picked };
}

/** A skeleton and its rings built from one rest mesh, living in the core; call dispose(). */
export class AutoRig {
  #core;
  #handle;
  #skeleton;
  constructor(core, handle) {
    this.#core = core;
    this.#handle = handle;
    this.#skeleton = handle.skeleton();
  }

  /** Skeleton Rest from { positions #V*3, indices #F*3 } → { ok, rig } or failure. */
  static build(core, { positions, indices }) {
    return guarded(core, () => {
      const handle = new core.module.AutoRigHandle();
      const r = handle.build(positions, indices);
      if (!r.ok) {
        handle.delete();
        return failure(r.error);
      }
      return { ok: true, rig: new AutoRig(core, handle) };
    });
  }

  /** { names, parents, positions #J*3, tips #J*3, restLocal #J*10, up, facing, left, height, notes } */
  get skeleton() {
    return this.#skeleton;
  }
  get jointCount() {
    return this.#skeleton.names.length;
  }
  /** The rest pose, Float32Array #J*10. */
  restPose() {
    return this.#skeleton.restLocal;
  }
  /** [{ joint, purpose, closed, faces, points }]: the cross-sections recorded on the rest mesh. */
  rings() {
    return guarded(this.#core, () => this.#handle.rings());
  }
  /** Skeleton Pose from a posed mesh of the same topology → { ok, local #J*10, positions #J*3 }. */
  pose(positions) {
    return guarded(this.#core, () => this.#handle.pose(positions));
  }
  /** Bone-heat weights → { ok, joints Uint16Array #V*4, weights Float32Array #V*4 }. */
  weights() {
    return guarded(this.#core, () => this.#handle.weights());
  }
  /** Mesh Deform of one pose; method 'dq' (dual quaternion) or 'linear' → { ok, positions #V*3 }. */
  deform(local, method = 'dq') {
    return guarded(this.#core, () => this.#handle.deform(local, method));
  }
  /** Pose Interpolate: `count` key poses from a to b spread over `frames` → { ok, keys: [{ frame, local }] }. */
  interpolate(a, b, count, frames) {
    return guarded(this.#core, () => {
      const r = this.#handle.interpolate(a, b, count);
      if (!r.ok) return r;
      const size = this.jointCount * JOINT_FLOATS;
      const keys = [];
      for (let k = 0; k < r.poses.length / size; k++)
        keys.push({ frame: count > 1 ? (k * frames) / (count - 1) : 0, local: r.poses.slice(k * size, (k + 1) * size) });
      return { ok: true, keys };
    });
  }
  /** The pose at a (fractional) frame between key poses → { ok, local }. */
  sampleKeys(keys, frame) {
    const size = this.jointCount * JOINT_FLOATS;
    const frames = Float32Array.from(keys.map((k) => k.frame));
    const poses = new Float32Array(keys.length * size);
    keys.forEach((k, i) => poses.set(k.local, i * size));
    return guarded(this.#core, () => this.#handle.sampleKeys(frames, poses, frame));
  }
  /** Pose Replace: a copy of keys with key `index` set to `local` (e.g. rig.pose(otherMesh).local). */
  replace(keys, index, local) {
    if (!(index >= 0 && index < keys.length)) return failure(`no key pose ${index} (there are ${keys.length})`);
    if (local?.length !== this.jointCount * JOINT_FLOATS) return failure(`a pose needs ${this.jointCount} x 10 numbers`);
    return { ok: true, keys: keys.map((k, i) => (i === index ? { frame: k.frame, local: Float32Array.from(local) } : k)) };
  }
  /** Pose Fix: turns `joint` (name) of a pose by quaternion [x, y, z, w] in its own frame → { ok, local }. */
  fix(local, joint, [x, y, z, w]) {
    return guarded(this.#core, () => this.#handle.fix(local, joint, x, y, z, w));
  }
  /** Mesh Deform over frames 0..frames between key poses → { ok, meshes: [Float32Array #V*3] }. */
  deformFrames(keys, frames, method = 'dq') {
    const meshes = [];
    for (let f = 0; f <= frames; f++) {
      const pose = this.sampleKeys(keys, f);
      if (!pose.ok) return pose;
      const m = this.deform(pose.local, method);
      if (!m.ok) return m;
      meshes.push(m.positions);
    }
    return { ok: true, meshes };
  }
  /** GLB: the rest mesh skinned to the skeleton, with the poses (Float32Array #J*10 each) as a clip. */
  exportGlb(poses = [], { fps = 24, clipName = 'preroll' } = {}) {
    const size = this.jointCount * JOINT_FLOATS;
    const all = new Float32Array(poses.length * size);
    poses.forEach((p, i) => all.set(p, i * size));
    return guarded(this.#core, () => this.#handle.exportGlb(all, fps, clipName));
  }
  /** The skeleton as JSON: joints with name, parent (name or null), world position (model space). */
  toJSON(positions = this.#skeleton.positions) {
    const { names, parents, up, facing, height, notes } = this.#skeleton;
    return {
      format: 'rigless-skeleton',
      hierarchy: 'cmu',
      height,
      up: Array.from(up),
      facing: Array.from(facing),
      joints: names.map((name, j) => ({
        name,
        parent: parents[j] < 0 ? null : names[parents[j]],
        position: Array.from(positions.subarray(3 * j, 3 * j + 3)),
      })),
      notes,
    };
  }
  dispose() {
    this.#handle?.delete();
    this.#handle = null;
  }
}

/**
 * An imported skinned mesh posed at a clip frame by its own skin (linear blend), for posed test
 * shapes and previews → { ok, positions #V*3 } or failure.
 */
export function skinAssetMesh(core, asset, meshIndex, clip, frame) {
  const mesh = asset.mesh(meshIndex);
  if (!mesh?.skinJoints || !mesh.inverseBind) return failure(`mesh ${meshIndex} is not skinned`);
  const model = asset.modelMatrices(clip, frame);
  if (!model) return failure(`no clip ${clip}`);
  const J = model.length / 16;
  const skin = new Float32Array(J * 16);
  for (let j = 0; j < J; j++) {
    const m = model.subarray(16 * j, 16 * j + 16);
    const ib = mesh.inverseBind.subarray(16 * j, 16 * j + 16);
    for (let c = 0; c < 4; c++)
      for (let r = 0; r < 4; r++) {
        let s = 0;
        for (let k = 0; k < 4; k++) s += m[k * 4 + r] * ib[c * 4 + k];
        skin[16 * j + c * 4 + r] = s;
      }
  }
  return guarded(core, () => core.module.autorigSkin(mesh.positions, mesh.skinJoints, mesh.skinWeights, skin, 'linear'));
}

/**
 * The rig route of the pre-roll (seed section 5.2.3): Skeleton Rest on the neutral, Skeleton Pose
 * on the target, `keys` key poses by Pose Interpolate over frames hold..frames (frames 0..hold
 * stay in the rest pose), Mesh Deform per frame.
 * → { ok, rig, keys, poses: [#J*10 per frame 0..frames], meshes: [#V*3 per frame], targetError }
 * (targetError: mean distance of the last frame to the target over its bbox diagonal). The
 * caller disposes rig.
 */
export function rigPreroll(core, { neutral, triangles, target, frames, hold = 0, keys = 2, method = 'dq' }) {
  if (!(Number.isInteger(frames) && frames >= 1)) return failure(`frames must be a whole number >= 1, got ${frames}`);
  if (!(Number.isInteger(hold) && hold >= 0 && hold < frames)) return failure(`hold must be in 0..${frames - 1}, got ${hold}`);
  if (target.length !== neutral.length) return failure(`the target has ${target.length / 3} vertices, the neutral ${neutral.length / 3}: same topology needed`);
  const built = AutoRig.build(core, { positions: neutral, indices: triangles });
  if (!built.ok) return failure(`neutral: ${built.error}`);
  const { rig } = built;
  const fail = (e) => {
    rig.dispose();
    return failure(e);
  };
  const posed = rig.pose(target);
  if (!posed.ok) return fail(`target: ${posed.error}`);
  const inter = rig.interpolate(rig.restPose(), posed.local, keys, frames - hold);
  if (!inter.ok) return fail(inter.error);
  const shifted = inter.keys.map((k) => ({ frame: k.frame + hold, local: k.local }));
  const poses = [];
  const meshes = [];
  for (let f = 0; f <= frames; f++) {
    const p = rig.sampleKeys(shifted, f);
    if (!p.ok) return fail(p.error);
    const m = rig.deform(p.local, method);
    if (!m.ok) return fail(m.error);
    poses.push(p.local);
    meshes.push(m.positions);
  }
  const last = meshes[frames];
  let sum = 0;
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < last.length; i += 3) {
    sum += Math.hypot(last[i] - target[i], last[i + 1] - target[i + 1], last[i + 2] - target[i + 2]);
    for (let k = 0; k < 3; k++) {
      lo[k] = Math.min(lo[k], target[i + k]);
      hi[k] = Math.max(hi[k], target[i + k]);
    }
  }
  const diagonal = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  return { ok: true, rig, keys: shifted, poses, meshes, targetError: sum / (last.length / 3) / diagonal };
}
