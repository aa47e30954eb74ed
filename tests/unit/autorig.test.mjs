// Auto-rig pre-roll route (issue 6): Skeleton Rest on real characters against their own rigs,
// A-pose and T-pose, facing/up found on rotated copies, Skeleton Pose and Mesh Deform against
// characters posed by their own skins.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { AutoRig, riggableMesh, skinAssetMesh } from '../../wasm/js/autorig.mjs';
import { hasData, readData } from './data.mjs';
import {
  GLTF_JOINTS, MATCHED, asymmetry, bboxDiagonal, inverseTranslation, jointErrors, makehumanJoints, makehumanTPose,
  makehumanVertices, meanDistance, mul4,
} from './autorig_fixtures.mjs';

let core;
beforeAll(async () => {
  core = await loadCore();
});

function load(rel) {
  const r = core.loadAsset(readData(rel), rel);
  expect(r.ok, r.error).toBe(true);
  return r.asset;
}

function build(mesh) {
  const r = AutoRig.build(core, mesh);
  expect(r.ok, r.error).toBe(true);
  return r.rig;
}

// Rotates #V*3 positions by the 3x3 row-major matrix m.
function rotate(p, m) {
  const out = new Float32Array(p.length);
  for (let i = 0; i < p.length; i += 3)
    for (let r = 0; r < 3; r++) out[i + r] = m[3 * r] * p[i] + m[3 * r + 1] * p[i + 1] + m[3 * r + 2] * p[i + 2];
  return out;
}

describe('Skeleton Rest on MakeHuman (A-pose)', () => {
  let body;
  let restTruth;
  beforeAll(() => {
    if (!hasData) return;
    const asset = load('meshes/makehuman_base.obj');
    body = riggableMesh(asset, 'body');
    asset.dispose();
    const all = makehumanVertices();
    restTruth = makehumanJoints((v) => all[v]);
  });

  it.skipIf(!hasData)('matches the MakeHuman rig: mean <= 3%, max <= 6% of the height; symmetric within 1%', () => {
    const rig = build(body);
    const sk = rig.skeleton;
    expect(sk.names).toHaveLength(27);
    expect(Array.from(sk.up, (v) => v + 0)).toEqual([0, 1, 0]);
    expect(Array.from(sk.facing, (v) => v + 0)).toEqual([0, 0, 1]);
    const e = jointErrors(sk, restTruth, sk.height);
    expect(e.mean).toBeLessThan(0.03);
    expect(e.max, `worst joint ${e.worst}`).toBeLessThan(0.06);
    expect(asymmetry(sk)).toBeLessThan(0.01);
    // Joints named after bones sit at the bone's start: hip above knee above ankle, shoulder outside the neck.
    const y = (n) => sk.positions[3 * sk.names.indexOf(n) + 1];
    expect(y('lfemur')).toBeGreaterThan(y('ltibia'));
    expect(y('ltibia')).toBeGreaterThan(y('lfoot'));
    expect(y('head')).toBeGreaterThan(y('lowerneck'));
    // Every ring cuts the mesh and is recorded with the faces it cuts.
    const rings = rig.rings();
    expect(rings.length).toBeGreaterThan(30);
    for (const r of rings) expect(r.faces.length).toBeGreaterThanOrEqual(3);
    rig.dispose();
  });

  it.skipIf(!hasData)('finds up and facing on a copy lying along X with the face towards -Z (same skeleton)', () => {
    // (x, y, z) -> (y, -z, -x): up (+Y) goes to +X, facing (+Z) to -Y.
    const turned = { positions: rotate(body.positions, [0, 1, 0, 0, 0, -1, -1, 0, 0]), indices: body.indices };
    const a = build(body);
    const b = build(turned);
    const sa = a.skeleton;
    const sb = b.skeleton;
    expect(Array.from(sb.up, (v) => v + 0)).toEqual([1, 0, 0]);
    expect(Array.from(sb.facing, (v) => v + 0)).toEqual([0, -1, 0]);
    const back = rotate(sb.positions, [0, 0, -1, 1, 0, 0, 0, -1, 0]);
    let worst = 0;
    for (let i = 0; i < back.length; i++) worst = Math.max(worst, Math.abs(back[i] - sa.positions[i]));
    expect(worst / sa.height).toBeLessThan(1e-3);
    a.dispose();
    b.dispose();
  });

  it.skipIf(!hasData)('duplicate vertices (every triangle its own corners) give the same skeleton', () => {
    const n = body.indices.length;
    const split = { positions: new Float32Array(n * 3), indices: new Uint32Array(n) };
    for (let i = 0; i < n; i++) {
      split.positions.set(body.positions.subarray(3 * body.indices[i], 3 * body.indices[i] + 3), 3 * i);
      split.indices[i] = i;
    }
    const a = build(body);
    const b = build(split);
    let worst = 0;
    for (let i = 0; i < a.skeleton.positions.length; i++)
      worst = Math.max(worst, Math.abs(a.skeleton.positions[i] - b.skeleton.positions[i]));
    expect(worst / a.skeleton.height).toBeLessThan(1e-4);
    // Bone heat works on the welded surface: the copies of one vertex get that vertex's weights.
    const w = b.weights();
    expect(w.ok, w.error).toBe(true);
    const wa = a.weights();
    let differ = 0;
    for (let i = 0; i < n; i++)
      for (let k = 0; k < 4; k++) {
        const j = 4 * body.indices[i] + k;
        if (w.joints[4 * i + k] !== wa.joints[j] && wa.weights[j] > 1e-6) differ++;
        differ += Math.abs(w.weights[4 * i + k] - wa.weights[j]) > 1e-5;
      }
    expect(differ).toBe(0);
    a.dispose();
    b.dispose();
  });

  // No character in ../shared/data is in a T-pose (RiggedFigure's and CesiumMan's arms hang 28°
  // below horizontal in their bind poses), so the T-pose is made from the real MakeHuman mesh by
  // MakeHuman's own skeleton (makehumanTPose), independent of the auto-rig.
  it.skipIf(!hasData)('T-pose made from the MakeHuman mesh by its own skeleton: within the bar', () => {
    const { positions, truth } = makehumanTPose(body.positions);
    const a = build(body);
    const t = build({ positions, indices: body.indices });
    const sk = a.skeleton;
    const st = t.skeleton;
    const sh = (n) => sk.names.indexOf(n);
    // The arms are horizontal in the truth, and the fingertips reach 30% wider apart than in the A-pose.
    for (const side of ['l', 'r']) {
      const [s, e] = [truth[`${side}humerus`], truth[`${side}radius`]];
      expect(Math.abs(e[1] - s[1]) / Math.hypot(e[0] - s[0], e[1] - s[1], e[2] - s[2])).toBeLessThan(0.02);
    }
    const span = (s) => Math.abs(s.tips[3 * sh('lhand')] - s.tips[3 * sh('rhand')]);
    expect(span(st)).toBeGreaterThan(1.3 * span(sk));
    const e = jointErrors(st, truth, st.height);
    expect(e.mean).toBeLessThan(0.03);
    expect(e.max, `worst joint ${e.worst}`).toBeLessThan(0.06);
    expect(asymmetry(st)).toBeLessThan(0.01);
    expect(st.names).toHaveLength(27);
    a.dispose();
    t.dispose();
  });
});

describe('Skeleton Rest on glTF characters (their bind pose, their rig as truth)', () => {
  for (const file of Object.keys(GLTF_JOINTS)) {
    it.skipIf(!hasData)(`${file}: mean <= 3%, max <= 6% of the height, symmetric within 1%`, () => {
      const asset = load(file);
      const mesh = riggableMesh(asset);
      const rig = build(mesh);
      const sk = rig.skeleton;
      const ib = asset.mesh(mesh.meshIndices[0]).inverseBind;
      const names = asset.info.jointNames;
      const truth = {};
      for (const n of MATCHED) {
        const j = names.indexOf(GLTF_JOINTS[file][n]);
        truth[n] = inverseTranslation(ib.subarray(16 * j, 16 * j + 16));
      }
      const e = jointErrors(sk, truth, sk.height);
      expect(e.mean).toBeLessThan(0.03);
      expect(e.max, `worst joint ${e.worst}`).toBeLessThan(0.06);
      expect(asymmetry(sk)).toBeLessThan(0.01);
      // Both files keep their mesh Z-up: found, not assumed.
      expect(Array.from(sk.up, (v) => v + 0)).toEqual([0, 0, 1]);
      rig.dispose();
      asset.dispose();
    });
  }

  it.skipIf(!hasData)('the Fox (a quadruped) is refused with a message, not given a wrong skeleton', () => {
    const asset = load('gltf/Fox.glb');
    const r = AutoRig.build(core, riggableMesh(asset));
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(/human/);
    asset.dispose();
  });
});

describe('Skeleton Pose and Mesh Deform on CesiumMan posed by its own skin', () => {
  it.skipIf(!hasData)('posed skeleton within the bar; deformed mesh within 2% of the posed bbox diagonal', () => {
    const file = 'gltf/CesiumMan.glb';
    const asset = load(file);
    const mesh = riggableMesh(asset);
    const rig = build(mesh);
    const names = asset.info.jointNames;
    const ib = asset.mesh(0).inverseBind;
    for (const frame of [12, 30]) {
      const posed = skinAssetMesh(core, asset, 0, 0, frame);
      expect(posed.ok, posed.error).toBe(true);
      const p = rig.pose(posed.positions);
      expect(p.ok, p.error).toBe(true);
      // Truth: the character's joints at that frame, in mesh space (model * inverse bind * bind position).
      const model = asset.modelMatrices(0, frame);
      const truth = {};
      for (const n of MATCHED) {
        const j = names.indexOf(GLTF_JOINTS[file][n]);
        const skin = mul4(model.subarray(16 * j, 16 * j + 16), ib.subarray(16 * j, 16 * j + 16));
        const b = inverseTranslation(ib.subarray(16 * j, 16 * j + 16));
        truth[n] = [0, 1, 2].map((r) => skin[r] * b[0] + skin[4 + r] * b[1] + skin[8 + r] * b[2] + skin[12 + r]);
      }
      const e = jointErrors(rig.skeleton, truth, rig.skeleton.height, p.positions);
      expect(e.mean).toBeLessThan(0.03);
      expect(e.max, `frame ${frame} worst joint ${e.worst}`).toBeLessThan(0.06);
      const diagonal = bboxDiagonal(posed.positions);
      for (const method of ['linear', 'dq']) {
        const d = rig.deform(p.local, method);
        expect(d.ok, d.error).toBe(true);
        expect(meanDistance(d.positions, posed.positions) / diagonal).toBeLessThan(0.02);
      }
      // Doing nothing is much worse: the rest mesh against the posed one.
      expect(meanDistance(mesh.positions, posed.positions) / diagonal).toBeGreaterThan(meanDistance(rig.deform(p.local, 'dq').positions, posed.positions) / diagonal);
    }
    rig.dispose();
    asset.dispose();
  });

  it.skipIf(!hasData)('bone-heat weights: 4 per vertex, non-negative, summing to 1; fingertips follow the hand', () => {
    const asset = load('gltf/CesiumMan.glb');
    const mesh = riggableMesh(asset);
    const rig = build(mesh);
    const w = rig.weights();
    expect(w.ok, w.error).toBe(true);
    const nv = mesh.positions.length / 3;
    expect(w.weights.length).toBe(nv * 4);
    for (let v = 0; v < nv; v++) {
      const s = w.weights[4 * v] + w.weights[4 * v + 1] + w.weights[4 * v + 2] + w.weights[4 * v + 3];
      expect(Math.abs(s - 1)).toBeLessThan(1e-4);
      for (let k = 0; k < 4; k++) expect(w.weights[4 * v + k]).toBeGreaterThanOrEqual(0);
    }
    const sk = rig.skeleton;
    const tip = sk.tips.subarray(3 * sk.names.indexOf('lhand'), 3 * sk.names.indexOf('lhand') + 3);
    let nearest = 0;
    let best = Infinity;
    for (let v = 0; v < nv; v++) {
      const d = Math.hypot(mesh.positions[3 * v] - tip[0], mesh.positions[3 * v + 1] - tip[1], mesh.positions[3 * v + 2] - tip[2]);
      if (d < best) [best, nearest] = [d, v];
    }
    expect(['lhand', 'lwrist']).toContain(sk.names[w.joints[4 * nearest]]);
    rig.dispose();
    asset.dispose();
  });
});
