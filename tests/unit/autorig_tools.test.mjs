// Auto-rig pose tools (Interpolate, Replace, Fix, key sampling), bad input, and the CLI:
// `rigless skeleton` and `rigless preroll --method rig`.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { AutoRig, riggableMesh, rigPreroll, skinAssetMesh } from '../../wasm/js/autorig.mjs';
import { dataPath, hasData, readData } from './data.mjs';

const cli = new URL('../../wasm/js/cli.mjs', import.meta.url).pathname;
const rigless = (...args) => spawnSync(process.execPath, [cli, ...args], { encoding: 'utf8' });
const tmp = mkdtempSync(join(tmpdir(), 'rigless-autorig-'));

let core;
beforeAll(async () => {
  core = await loadCore();
});

function cesium() {
  const r = core.loadAsset(readData('gltf/CesiumMan.glb'), 'CesiumMan.glb');
  expect(r.ok, r.error).toBe(true);
  const mesh = riggableMesh(r.asset);
  const built = AutoRig.build(core, mesh);
  expect(built.ok, built.error).toBe(true);
  return { asset: r.asset, mesh, rig: built.rig };
}

const quat = (pose, j) => Array.from(pose.subarray(10 * j + 3, 10 * j + 7));
const angleBetween = (a, b) => 2 * Math.acos(Math.min(1, Math.abs(a.reduce((s, v, k) => s + v * b[k], 0))));

describe('pose tools', () => {
  it.skipIf(!hasData)('Pose Interpolate: 6 keys over 48 frames, ends exact, rotations split evenly, root on the straight path', () => {
    const { asset, rig } = cesium();
    const posed = rig.pose(skinAssetMesh(core, asset, 0, 0, 20).positions);
    expect(posed.ok, posed.error).toBe(true);
    const rest = rig.restPose();
    const r = rig.interpolate(rest, posed.local, 6, 48);
    expect(r.ok, r.error).toBe(true);
    expect(r.keys.map((k) => k.frame)).toEqual([0, 9.6, 19.2, 28.8, 38.4, 48]);
    for (let i = 0; i < rest.length; i++) {
      expect(r.keys[0].local[i]).toBeCloseTo(rest[i], 5);
      expect(Math.abs(r.keys[5].local[i]) - Math.abs(posed.local[i])).toBeCloseTo(0, 5);
    }
    const J = rig.jointCount;
    for (let j = 0; j < J; j++) {
      const total = angleBetween(quat(rest, j), quat(posed.local, j));
      if (total < 1e-3) continue;
      expect(angleBetween(quat(rest, j), quat(r.keys[2].local, j))).toBeCloseTo(total * 0.4, 3);
    }
    // The root moves on the straight line between its two positions.
    const at = (p, k) => p[k];
    for (let k = 0; k < 3; k++) expect(at(r.keys[1].local, k)).toBeCloseTo(rest[k] + 0.2 * (posed.local[k] - rest[k]), 5);
    // Sampling between keys lands between them; outside the keys it holds the ends.
    const mid = rig.sampleKeys(r.keys, 14.4);
    expect(mid.ok, mid.error).toBe(true);
    for (let k = 0; k < 3; k++) expect(mid.local[k]).toBeCloseTo(0.5 * (r.keys[1].local[k] + r.keys[2].local[k]), 5);
    expect(Array.from(rig.sampleKeys(r.keys, 100).local)).toEqual(Array.from(r.keys[5].local));
    rig.dispose();
    asset.dispose();
  });

  it.skipIf(!hasData)('Pose Replace swaps one key for a skeleton from another mesh; Pose Fix turns one joint, its children follow', () => {
    const { asset, rig } = cesium();
    const a = rig.pose(skinAssetMesh(core, asset, 0, 0, 5).positions);
    const b = rig.pose(skinAssetMesh(core, asset, 0, 0, 30).positions);
    const keys = rig.interpolate(rig.restPose(), a.local, 3, 24).keys;
    const replaced = rig.replace(keys, 1, b.local);
    expect(replaced.ok).toBe(true);
    expect(Array.from(replaced.keys[1].local)).toEqual(Array.from(b.local));
    expect(replaced.keys[0]).toBe(keys[0]);
    expect(rig.replace(keys, 7, b.local).ok).toBe(false);

    // Turn the left elbow 60 degrees about its own X axis.
    const half = Math.PI / 6;
    const fixed = rig.fix(a.local, 'lradius', [Math.sin(half), 0, 0, Math.cos(half)]);
    expect(fixed.ok, fixed.error).toBe(true);
    const before = rig.deform(a.local, 'linear');
    const after = rig.deform(fixed.local, 'linear');
    expect(before.ok && after.ok).toBe(true);
    const r = rig.fix(a.local, 'nose', [0, 0, 0, 1]);
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(/no joint named 'nose'/);
    // The mesh moved only where the left forearm is weighted.
    let moved = 0;
    for (let i = 0; i < before.positions.length; i += 3)
      if (Math.hypot(before.positions[i] - after.positions[i], before.positions[i + 1] - after.positions[i + 1], before.positions[i + 2] - after.positions[i + 2]) > 1e-4) moved++;
    expect(moved).toBeGreaterThan(20);
    expect(moved).toBeLessThan(before.positions.length / 3 / 4);
    rig.dispose();
    asset.dispose();
  });

  it.skipIf(!hasData)('rigPreroll: frames 0..hold rest, last frame near the target, GLB with skin and clip', () => {
    const { asset, mesh, rig } = cesium();
    rig.dispose();
    const target = skinAssetMesh(core, asset, 0, 0, 24).positions;
    const r = rigPreroll(core, { neutral: mesh.positions, triangles: mesh.indices, target, frames: 12, hold: 2, keys: 4 });
    expect(r.ok, r.error).toBe(true);
    expect(r.meshes).toHaveLength(13);
    expect(r.targetError).toBeLessThan(0.02);
    let still = 0;
    for (let i = 0; i < mesh.positions.length; i++) still = Math.max(still, Math.abs(r.meshes[2][i] - r.meshes[0][i]));
    expect(still).toBeLessThan(1e-3);
    const glb = r.rig.exportGlb(r.poses, { fps: 24 });
    expect(glb.ok, glb.error).toBe(true);
    const back = core.loadAsset(glb.bytes, 'preroll.glb');
    expect(back.ok, back.error).toBe(true);
    expect(back.asset.info.jointNames).toContain('lhumerus');
    expect(back.asset.info.clips[0].frames).toBe(13);
    expect(back.asset.info.meshes[0].skinned).toBe(true);
    back.asset.dispose();
    r.rig.dispose();
    asset.dispose();
  });
});

describe('bad input', () => {
  it.skipIf(!hasData)('a posed mesh of another topology is refused by name', () => {
    const { asset, rig } = cesium();
    const r = rig.pose(new Float32Array(30));
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(/topology/);
    rig.dispose();
    asset.dispose();
  });

  it('a non-human shape (a tube) and an empty mesh are refused with a message', () => {
    // A closed cylinder along +Y: mirror-symmetric, but no legs.
    const seg = 24;
    const rings = 20;
    const positions = [];
    const indices = [];
    for (let r = 0; r < rings; r++)
      for (let s = 0; s < seg; s++) positions.push(Math.cos((2 * Math.PI * s) / seg), (10 * r) / (rings - 1), Math.sin((2 * Math.PI * s) / seg));
    for (let r = 0; r + 1 < rings; r++)
      for (let s = 0; s < seg; s++) {
        const a = r * seg + s;
        const b = r * seg + ((s + 1) % seg);
        indices.push(a, b + seg, b, a, a + seg, b + seg);
      }
    const tube = AutoRig.build(core, { positions: Float32Array.from(positions), indices: Uint32Array.from(indices) });
    expect(tube.ok).toBe(false);
    expect(tube.error).toMatch(/human|legs|feet/);
    const empty = AutoRig.build(core, { positions: new Float32Array(), indices: new Uint32Array() });
    expect(empty.ok).toBe(false);
    expect(empty.error).toMatch(/empty/);
    expect(core.broken).toBe(false);
  });
});

describe('rigless skeleton / preroll --method rig', () => {
  it.skipIf(!hasData)('writes the CMU skeleton as JSON (name, parent, world position) and a report', () => {
    const out = join(tmp, 'mh.json');
    const report = join(tmp, 'mh_report.json');
    const r = rigless('skeleton', dataPath('meshes/makehuman_base.obj'), '--mesh', 'body', '--out', out, '--report', report);
    expect(r.status, r.stderr).toBe(0);
    const skel = JSON.parse(readFileSync(out, 'utf8'));
    expect(skel.joints).toHaveLength(27);
    const byName = Object.fromEntries(skel.joints.map((j) => [j.name, j]));
    expect(byName.root.parent).toBe(null);
    expect(byName.ltibia.parent).toBe('lfemur');
    expect(byName.lhand.parent).toBe('lwrist');
    expect(byName.head.position[1]).toBeGreaterThan(byName.lfemur.position[1]);
    const rep = JSON.parse(readFileSync(report, 'utf8'));
    expect(rep.frame.up).toEqual([0, 1, 0]);
    expect(rep.rings.length).toBeGreaterThan(30);
  });

  it.skipIf(!hasData)('--posed and .glb: the skinned mesh with the posed frame; a quadruped exits 2', () => {
    const out = join(tmp, 'cesium.glb');
    const r = rigless('skeleton', dataPath('gltf/CesiumMan.glb'), '--posed', dataPath('gltf/CesiumMan.glb'), '--out', out);
    expect(r.status, r.stderr).toBe(0);
    const back = core.loadAsset(new Uint8Array(readFileSync(out)), 'cesium.glb');
    expect(back.ok, back.error).toBe(true);
    expect(back.asset.info.meshes[0].skinned).toBe(true);
    back.asset.dispose();
    const fox = rigless('skeleton', dataPath('gltf/Fox.glb'), '--out', join(tmp, 'fox.json'));
    expect(fox.status).toBe(2);
    expect(fox.stderr).toMatch(/^rigless: error: .*human/);
  });

  it.skipIf(!hasData)('preroll --method rig writes a skinned GLB with frames 0..N', () => {
    const out = join(tmp, 'rig_preroll.glb');
    const f = dataPath('gltf/CesiumMan.glb');
    const r = rigless('preroll', '--from', f, '--to', f, '--frames', '8', '--method', 'rig', '--out', out);
    expect(r.status, r.stderr).toBe(0);
    expect(r.stdout).toMatch(/rig: 27 joints/);
    const back = core.loadAsset(new Uint8Array(readFileSync(out)), 'rig_preroll.glb');
    expect(back.ok, back.error).toBe(true);
    expect(back.asset.info.clips[0].frames).toBe(9);
    back.asset.dispose();
  });
});
