// USD export checked by Pixar's own library (usd-core, installed by `node scripts/setup.mjs
// --test-oracles` into wasm/build/pyenv): the stage opens, its validators report no error, and
// the joint transforms, skinned points and point-cache points UsdSkel / UsdGeom read back equal
// ours within 1e-5.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { makeTube } from '../../wasm/js/preroll.mjs';
import { usdaOfAsset } from '../../wasm/js/usd.mjs';
import { usdPython } from '../../scripts/usd_oracle.mjs';
import { dataPath, hasData, readData } from './data.mjs';
import { skinnedPoints } from './geometry.mjs';

const cli = new URL('../../wasm/js/cli.mjs', import.meta.url).pathname;
const readStage = new URL('./usd/read_stage.py', import.meta.url).pathname;
const rigless = (...args) => spawnSync(process.execPath, [cli, ...args], { encoding: 'utf8' });
const tmp = mkdtempSync(join(tmpdir(), 'rigless-usd-'));

/** What usd-core reads from a stage (see usd/read_stage.py). */
function usdFacts(path) {
  const r = spawnSync(usdPython, [readStage, path], { encoding: 'utf8', maxBuffer: 1 << 28 });
  if (r.status !== 0) throw new Error(`read_stage.py ${path}: ${r.stderr}`);
  return JSON.parse(r.stdout);
}

function trsMatrix(p, at) {
  const [tx, ty, tz, x, y, z, w, sx, sy, sz] = Array.from(p.subarray(at, at + 10));
  return [
    [(1 - 2 * (y * y + z * z)) * sx, 2 * (x * y + z * w) * sx, 2 * (x * z - y * w) * sx, 0],
    [2 * (x * y - z * w) * sy, (1 - 2 * (x * x + z * z)) * sy, 2 * (y * z + x * w) * sy, 0],
    [2 * (x * z + y * w) * sz, 2 * (y * z - x * w) * sz, (1 - 2 * (x * x + y * y)) * sz, 0],
    [tx, ty, tz, 1],
  ];
}
function maxDiff(a, b) {
  const [x, y] = [a.flat(2), b.flat(2)];
  expect(x.length).toBe(y.length);
  let worst = 0;
  for (let i = 0; i < x.length; i++) worst = Math.max(worst, Math.abs(x[i] - y[i]));
  return worst;
}

let core;
beforeAll(async () => {
  core = await loadCore();
  if (!existsSync(usdPython)) throw new Error(`usd-core is not installed: run node scripts/setup.mjs --test-oracles (${usdPython} is missing)`);
});

function checkSkelStage(asset, path, clip = 0) {
  const facts = usdFacts(path);
  expect(facts.errors).toEqual([]);
  expect(facts.validators.length).toBeGreaterThan(10);
  const { info } = asset;
  const c = info.clips[clip];
  expect([facts.upAxis, facts.metersPerUnit]).toEqual(['Y', 1]);
  expect(facts.timeCodesPerSecond).toBeCloseTo(c.fps, 4);
  expect([facts.startTimeCode, facts.endTimeCode]).toEqual([0, c.frames - 1]);
  const [skel] = facts.skeletons;
  expect(skel.valid).toBe(true);
  expect(skel.jointNames).toEqual(info.jointNames);
  const rest = asset.restLocal();
  expect(maxDiff(skel.rest, info.jointNames.map((_, j) => trsMatrix(rest, 10 * j)))).toBeLessThan(1e-5);
  // Every frame's local joint transforms as UsdSkel computes them from the animation.
  expect(skel.animation.times).toEqual(Array.from({ length: c.frames }, (_, f) => f));
  const local = asset.clipLocal(clip);
  const J = info.jointNames.length;
  let worst = 0;
  skel.animation.local.forEach((frame, f) => (worst = Math.max(worst, maxDiff(frame, frame.map((_, j) => trsMatrix(local, (f * J + j) * 10))))));
  expect(worst).toBeLessThan(1e-5);
  // Skinned points of UsdSkel against our own skinning through the core's FK.
  facts.meshes.forEach((m, i) => {
    expect(m.points[0].length).toBe(asset.mesh(i).positions.length / 3);
    if (!m.skinnedPoints) return;
    const size = Math.max(...asset.mesh(i).positions.map(Math.abs));
    m.skinnedPoints.forEach(({ time, points }) => expect(maxDiff(points, skinnedPoints(asset, i, clip, time)) / Math.max(size, 1), `mesh ${i} frame ${time}`).toBeLessThan(1e-5));
  });
  return facts;
}

describe('USD export read back by usd-core', () => {
  it('the built-in walk sample: a valid UsdSkel stage with the clip exact', () => {
    const r = core.sample('walk');
    expect(r.ok).toBe(true);
    const path = join(tmp, 'walk.usda');
    const u = usdaOfAsset(r.asset, 0);
    expect(u.ok).toBe(true);
    writeFileSync(path, u.bytes);
    checkSkelStage(r.asset, path);
    r.asset.dispose();
  });

  it.skipIf(!hasData)('rigless convert FBX -> USDA: skeleton, clip and skinned mesh as usd-core reads them', () => {
    for (const file of ['fbx/ufbx_maya_game_sausage_7500_binary_wiggle.fbx', 'fbx/ufbx_max_transformed_skin_7500_ascii.fbx', 'gltf/CesiumMan.glb']) {
      if (!existsSync(dataPath(file))) continue;
      const out = join(tmp, file.replace(/\W/g, '_') + '.usda');
      const r = rigless('convert', dataPath(file), out);
      expect(r.status, r.stderr).toBe(0);
      const asset = core.loadAsset(readData(file), file).asset;
      const facts = checkSkelStage(asset, out);
      expect(facts.meshes.some((m) => m.skinnedPoints)).toBe(true);
      asset.dispose();
    }
  });

  it.skipIf(!hasData)('FBX blend shapes: BlendShape prims whose animated weights deform as ours', () => {
    for (const file of ['fbx/ufbx_maya_blend_shape_cube_7700_ascii.fbx', 'fbx/ufbx_blender440_shape_weight_anim_7400_binary.fbx']) {
      if (!existsSync(dataPath(file))) continue;
      const out = join(tmp, file.replace(/\W/g, '_') + '.usda');
      expect(rigless('convert', dataPath(file), out).status).toBe(0);
      const asset = core.loadAsset(readData(file), file).asset;
      const facts = usdFacts(out);
      expect(facts.errors).toEqual([]);
      const i = asset.info.meshes.findIndex((m) => m.morphTargets > 0);
      const m = asset.mesh(i);
      const [w] = asset.info.clips[0].morphWeights;
      const blended = facts.meshes[i].blendedPoints;
      expect(blended.length).toBeGreaterThan(1);
      let moved = 0;
      for (const { time, points } of blended) {
        const ours = Array.from({ length: m.positions.length / 3 }, (_, v) =>
          [0, 1, 2].map((k) => m.positions[3 * v + k] + m.morphTargets.reduce((s, t, n) => s + w.weights[time * w.targets + n] * t.deltas[3 * v + k], 0)));
        expect(maxDiff(points, ours), `${file} frame ${time}`).toBeLessThan(1e-5);
        moved = Math.max(moved, maxDiff(points, Array.from({ length: m.positions.length / 3 }, (_, v) => Array.from(m.positions.subarray(3 * v, 3 * v + 3)))));
      }
      expect(moved, `${file}: the shapes move the points`).toBeGreaterThan(1e-3 * Math.max(...m.positions.map(Math.abs)));
      asset.dispose();
    }
  });

  it.skipIf(!hasData)('rigless adapt --out OUT.usda writes the adapted clip as UsdSkel', () => {
    const walk = dataPath('mocap/cmu_02_01_walk.bvh');
    const out = join(tmp, 'stairs.usda'), glb = join(tmp, 'stairs.glb');
    for (const o of [out, glb]) expect(rigless('adapt', walk, '--terrain', 'stairs', '--out', o).status).toBe(0);
    const adapted = core.loadAsset(new Uint8Array(readFileSync(glb)), 'stairs.glb', { unitScale: 1 }).asset;
    checkSkelStage(adapted, out);
    adapted.dispose();
  });

  it('rigless adapt --agents --usd: the crowd as one stage, a SkelRoot per agent equal to its GLB', () => {
    const agents = join(tmp, 'agents.json'), dir = join(tmp, 'crowd'), usda = join(tmp, 'crowd.usda');
    writeFileSync(agents, JSON.stringify([
      { clip: 'sample:walk', position: [0, 0], heading: 0 },
      { clip: 'sample:walk', position: [3, 1], heading: 90, offset: 6, frames: 60 },
    ]));
    const r = rigless('adapt', '--agents', agents, '--terrain', 'stairs', '--out', dir, '--usd', usda, '--workers', '1');
    expect(r.status, r.stderr).toBe(0);
    const facts = usdFacts(usda);
    expect(facts.errors).toEqual([]);
    expect(facts.skeletons.map((s) => s.path)).toEqual(['/Crowd/agent_0000/Skeleton', '/Crowd/agent_0001/Skeleton']);
    const glbs = ['agent-0000.glb', 'agent-0001.glb'].map((f) => core.loadAsset(new Uint8Array(readFileSync(join(dir, f))), f, { unitScale: 1 }).asset);
    expect(facts.endTimeCode).toBe(Math.max(...glbs.map((a) => a.info.clips[0].frames)) - 1);
    glbs.forEach((a, k) => {
      const skel = facts.skeletons[k];
      expect(skel.animation.times).toHaveLength(a.info.clips[0].frames);
      const local = a.clipLocal(0), J = a.info.jointNames.length;
      let worst = 0;
      skel.animation.local.forEach((frame, f) => (worst = Math.max(worst, maxDiff(frame, frame.map((_, j) => trsMatrix(local, (f * J + j) * 10))))));
      expect(worst, `agent ${k}`).toBeLessThan(1e-5);
      a.dispose();
    });
  });

  it('rigless preroll --out OUT.usda: a Mesh whose time-sampled points are the OBJ sequence', () => {
    const write = (name, bend, twist) => {
      const t = makeTube(core, { bend, twist });
      const path = join(tmp, name);
      const obj = ['# tube', ...Array.from({ length: t.positions.length / 3 }, (_, i) => `v ${t.positions.subarray(3 * i, 3 * i + 3).join(' ')}`),
        ...Array.from({ length: t.triangles.length / 3 }, (_, i) => `f ${Array.from(t.triangles.subarray(3 * i, 3 * i + 3), (k) => k + 1).join(' ')}`)].join('\n');
      writeFileSync(path, obj + '\n');
      return path;
    };
    const from = write('neutral.obj', 0, 0), to = write('target.obj', 90, 45);
    const usda = join(tmp, 'preroll.usda'), seq = join(tmp, 'seq', 'p.%04d.obj');
    expect(rigless('preroll', '--from', from, '--to', to, '--frames', '6', '--align', 'none', '--fps', '24', '--out', usda).status).toBe(0);
    expect(rigless('preroll', '--from', from, '--to', to, '--frames', '6', '--align', 'none', '--out', seq).status).toBe(0);
    const facts = usdFacts(usda);
    expect(facts.errors).toEqual([]);
    expect([facts.upAxis, facts.metersPerUnit, facts.timeCodesPerSecond, facts.startTimeCode, facts.endTimeCode]).toEqual(['Y', 1, 24, 0, 6]);
    const [mesh] = facts.meshes;
    expect(mesh.times).toEqual([0, 1, 2, 3, 4, 5, 6]);
    expect(mesh.normalTimes).toEqual(mesh.times);
    for (let f = 0; f <= 6; f++) {
      const frame = core.loadAsset(new Uint8Array(readFileSync(join(tmp, 'seq', `p.${String(f).padStart(4, '0')}.obj`))), 'f.obj').asset;
      const p = frame.mesh(0).positions;
      expect(maxDiff(mesh.points[f], Array.from({ length: p.length / 3 }, (_, i) => Array.from(p.subarray(3 * i, 3 * i + 3)))), `frame ${f}`).toBeLessThan(1e-5);
      if (f === 0) expect(mesh.faceVertexIndices).toEqual(Array.from(frame.mesh(0).indices));
      frame.dispose();
    }
  });

  it('rigless preroll --end-frame F --out OUT.usda: the time codes are the shot frame numbers', () => {
    const t = makeTube(core, { bend: 0, twist: 0 }), u = makeTube(core, { bend: 60, twist: 0 });
    const obj = (m) => [...Array.from({ length: m.positions.length / 3 }, (_, i) => `v ${m.positions.subarray(3 * i, 3 * i + 3).join(' ')}`),
      ...Array.from({ length: m.triangles.length / 3 }, (_, i) => `f ${Array.from(m.triangles.subarray(3 * i, 3 * i + 3), (k) => k + 1).join(' ')}`)].join('\n') + '\n';
    const [from, to, usda] = ['n.obj', 't.obj', 'shot.usda'].map((n) => join(tmp, n));
    writeFileSync(from, obj(t));
    writeFileSync(to, obj(u));
    expect(rigless('preroll', '--from', from, '--to', to, '--frames', '24', '--end-frame', '1001', '--align', 'none', '--out', usda).status).toBe(0);
    const facts = usdFacts(usda);
    expect(facts.errors).toEqual([]);
    expect([facts.startTimeCode, facts.endTimeCode]).toEqual([977, 1001]);
    expect(facts.meshes[0].times).toEqual(Array.from({ length: 25 }, (_, f) => 977 + f));
  });

  it('the oracle is not blind: a skinned mesh without SkelBindingAPI is an error', () => {
    const r = core.sample('walk');
    const text = new TextDecoder().decode(usdaOfAsset(r.asset, 0).bytes);
    r.asset.dispose();
    if (!/def Mesh/.test(text)) return; // the sample has no mesh: covered by the FBX files
    const broken = text.replace(/def Mesh ("[^"]*") \(\n\s*prepend apiSchemas = \["SkelBindingAPI"\]\n\s*\)/, 'def Mesh $1');
    expect(broken).not.toBe(text);
    const path = join(tmp, 'broken.usda');
    writeFileSync(path, broken);
    expect(usdFacts(path).errors.join('\n')).toMatch(/SkelBindingAPI/);
  });
});
