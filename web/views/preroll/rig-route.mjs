// The rig route of the pre-roll view (seed section 5.2): Skeleton Rest on the neutral,
// Skeleton Pose on the target, preroll.keys key poses by Pose Interpolate (wasm/js/autorig.mjs
// rigPreroll), the state's pose fixes on those keys (Pose Fix), Mesh Deform per frame, and the same
// figures as the Poisson route (measures.mjs).
import * as THREE from 'three';
import { rigPreroll } from '../../../wasm/js/autorig.mjs';
import { sequenceFigures } from './measures.mjs';
import { rotationQuaternion } from './preroll-state.mjs';
import { shapeKey } from './shapes.mjs';

/** The inputs that need a new rig (pose fixes only re-deform). */
export const rigKey = (p) => JSON.stringify([shapeKey(p), p['preroll.frames'], p['preroll.hold'], p['preroll.keys']]);

/** Model-space joint positions Float32Array #J*3 of local TRS poses (#J*10) under parents (#J, -1 = root). */
export function jointPositions(local, parents) {
  const J = parents.length;
  const world = new Array(J);
  const m = new THREE.Matrix4();
  const at = (j) => {
    if (world[j]) return world[j];
    const o = 10 * j;
    m.compose(new THREE.Vector3(local[o], local[o + 1], local[o + 2]), new THREE.Quaternion(local[o + 3], local[o + 4], local[o + 5], local[o + 6]), new THREE.Vector3(local[o + 7], local[o + 8], local[o + 9]));
    world[j] = parents[j] < 0 ? m.clone() : at(parents[j]).clone().multiply(m);
    return world[j];
  };
  const out = new Float32Array(3 * J);
  for (let j = 0; j < J; j++) {
    const e = at(j).elements;
    out.set([e[12], e[13], e[14]], 3 * j);
  }
  return out;
}

export class RigRoute {
  /** result: a rigPreroll result; made by build(). */
  constructor(result, triangles, frames, hold) {
    this.rig = result.rig;
    this.baseKeys = result.keys;
    this.targetError = result.targetError;
    this.triangles = triangles;
    this.frames = frames;
    this.hold = hold;
    this.fixKey = null;
  }

  /** → { ok, route } or { ok: false, error } (e.g. a shape that is not a human body). */
  static build(core, shapes, params) {
    const frames = params['preroll.frames'];
    const hold = params['preroll.hold'];
    const r = rigPreroll(core, { neutral: shapes.neutral, triangles: shapes.triangles, target: shapes.target, frames, hold, keys: params['preroll.keys'] });
    return r.ok ? { ok: true, route: new RigRoute(r, shapes.triangles, frames, hold) } : r;
  }

  get names() {
    return this.rig.skeleton.names;
  }

  /**
   * The key poses with the state's pose fixes, then every frame: poses (#J*10), meshes (#V*3), joint
   * positions (#J*3) and the figures. → { ok, problems: [fixes that could not be applied] }.
   */
  apply(fixes) {
    const key = JSON.stringify(fixes);
    if (key === this.fixKey) return { ok: true, problems: this.problems };
    const keys = this.baseKeys.map((k) => ({ frame: k.frame, local: k.local }));
    const problems = [];
    for (const fix of fixes) {
      if (fix.key >= keys.length) {
        problems.push(`the pose fix of ${fix.joint} on key pose ${fix.key} is ignored: there are ${keys.length} key poses`);
        continue;
      }
      const r = this.rig.fix(keys[fix.key].local, fix.joint, rotationQuaternion(fix.rotate));
      if (r.ok) keys[fix.key] = { frame: keys[fix.key].frame, local: r.local };
      else problems.push(`pose fix on key pose ${fix.key}: ${r.error}`);
    }
    const poses = [];
    const meshes = [];
    for (let f = 0; f <= this.frames; f++) {
      const p = this.rig.sampleKeys(keys, f);
      const m = p.ok ? this.rig.deform(p.local, 'dq') : p;
      if (!m.ok) return { ok: false, error: `Mesh Deform of frame ${f}: ${m.error}` };
      poses.push(p.local);
      meshes.push(m.positions);
    }
    const parents = this.rig.skeleton.parents;
    const span = this.frames - this.hold;
    Object.assign(this, {
      keys,
      poses,
      meshes,
      joints: poses.map((p) => jointPositions(p, parents)),
      figures: sequenceFigures(meshes, this.triangles, (f) => Math.min(1, Math.max(0, (f - this.hold) / span))),
      fixKey: key,
      problems,
    });
    return { ok: true, problems };
  }

  /** The skinned rest mesh with the pre-roll as its clip, GLB bytes → { ok, bytes }. */
  exportGlb(fps) {
    return this.rig.exportGlb(this.poses, { fps, clipName: 'preroll' });
  }

  dispose() {
    this.rig.dispose();
  }
}
