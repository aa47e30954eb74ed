// USD import through TinyUSDZ (compiled into the core), checked two ways: our own exports read
// back equal the asset they came from, and stages authored by Pixar's usd-core as a DCC writes
// them (tests/unit/usd/write_stages.py: Z up, centimetres, time codes from 1001, remapped mesh
// joints, a geomBindTransform, a sparse blend shape; a point cache) import with the joints,
// frames, world transforms and skinned points that UsdSkel itself computes, as .usda, .usdc and
// .usdz. Corrupt and truncated stages are refused with one line.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { makeTube } from '../../wasm/js/preroll.mjs';
import { usdaOfAsset, usdaOfPointCache } from '../../wasm/js/usd.mjs';
import { usdPython } from '../../scripts/usd_oracle.mjs';
import { dataPath, hasData, readData } from './data.mjs';
import { skinnedPoints } from './geometry.mjs';

const cli = new URL('../../wasm/js/cli.mjs', import.meta.url).pathname;
const writeStages = new URL('./usd/write_stages.py', import.meta.url).pathname;
const rigless = (...args) => spawnSync(process.execPath, [cli, ...args], { encoding: 'utf8' });
const tmp = mkdtempSync(join(tmpdir(), 'rigless-usd-import-'));
const read = (path) => new Uint8Array(readFileSync(path));

let core, facts;
beforeAll(async () => {
  core = await loadCore();
  if (!existsSync(usdPython)) throw new Error(`usd-core is not installed: run node scripts/setup.mjs --test-oracles (${usdPython} is missing)`);
  const r = spawnSync(usdPython, [writeStages, tmp], { encoding: 'utf8', maxBuffer: 1 << 28 });
  if (r.status !== 0) throw new Error(`write_stages.py: ${r.stderr}`);
  facts = JSON.parse(r.stdout);
});

const worstOf = (a, b) => {
  expect(a.length).toBe(b.length);
  let worst = 0;
  for (let i = 0; i < a.length; i++) worst = Math.max(worst, Math.abs(a[i] - b[i]));
  return worst;
};

// TRS (t xyz, q xyzw, s xyz) -> 3x4 matrix entries: q and -q give the same.
function trsMatrix(p, at) {
  const [tx, ty, tz, x, y, z, w, sx, sy, sz] = Array.from(p.subarray(at, at + 10));
  return [(1 - 2 * (y * y + z * z)) * sx, 2 * (x * y + z * w) * sx, 2 * (x * z - y * w) * sx,
    2 * (x * y - z * w) * sy, (1 - 2 * (x * x + z * z)) * sy, 2 * (y * z + x * w) * sy,
    2 * (x * z + y * w) * sz, 2 * (y * z - x * w) * sz, (1 - 2 * (x * x + y * y)) * sz, tx, ty, tz];
}

function load(bytes, name) {
  const r = core.loadAsset(bytes, name);
  expect(r.ok, r.error).toBe(true);
  return r.asset;
}

// Everything an asset holds, as plain arrays, for comparing a source with its re-import.
function compareAssets(source, back, label) {
  const [a, b] = [source.info, back.info];
  expect(b.jointNames, label).toEqual(a.jointNames);
  expect(b.parents, label).toEqual(a.parents);
  const [ra, rb] = [source.restLocal(), back.restLocal()];
  for (let j = 0; j < a.jointNames.length; j++) expect(worstOf(trsMatrix(rb, 10 * j), trsMatrix(ra, 10 * j)), `${label}: rest ${j}`).toBeLessThan(1e-5);
  expect(b.clips.map((c) => [c.frames, c.fps]), label).toEqual(a.clips.map((c) => [c.frames, c.fps]));
  a.clips.forEach((_, k) => {
    // Quaternions q and -q are one rotation: compare the model matrices, which FK makes from them.
    for (let f = 0; f < a.clips[k].frames; f++)
      expect(worstOf(back.modelMatrices(k, f), source.modelMatrices(k, f)), `${label}: clip ${k} frame ${f}`).toBeLessThan(1e-5);
  });
  expect(b.meshes.length, label).toBe(a.meshes.length);
  a.meshes.forEach((_, i) => {
    const [m, n] = [source.mesh(i), back.mesh(i)];
    expect(worstOf(n.positions, m.positions), `${label}: mesh ${i} points`).toBeLessThan(1e-5);
    expect(Array.from(n.indices), `${label}: mesh ${i} triangles`).toEqual(Array.from(m.indices));
    if (m.uvs) expect(worstOf(n.uvs, m.uvs), `${label}: mesh ${i} uvs`).toBeLessThan(1e-6);
    expect(Boolean(n.skinJoints), label).toBe(Boolean(m.skinJoints));
    if (m.skinJoints) {
      // Influences in any order: compare each vertex's joint -> weight map.
      for (let v = 0; v < m.skinJoints.length / 4; v++) {
        const weights = (x) => {
          const w = {};
          for (let k = 0; k < 4; k++) if (x.skinWeights[4 * v + k] > 0) w[x.skinJoints[4 * v + k]] = (w[x.skinJoints[4 * v + k]] ?? 0) + x.skinWeights[4 * v + k];
          return w;
        };
        const [wm, wn] = [weights(m), weights(n)];
        expect(Object.keys(wn).sort(), `${label}: vertex ${v} joints`).toEqual(Object.keys(wm).sort());
        for (const j of Object.keys(wm)) expect(Math.abs(wn[j] - wm[j])).toBeLessThan(1e-6);
      }
    }
    expect(n.morphTargets.length, label).toBe(m.morphTargets.length);
    m.morphTargets.forEach((t, k) => expect(worstOf(n.morphTargets[k].deltas, t.deltas), `${label}: mesh ${i} target ${k}`).toBeLessThan(1e-5));
  });
}

// The usd-core variants of one of our stages: .usdc (crate) and .usdz (package).
function crateAndPackage(usda) {
  const stem = usda.replace(/\.usda$/, '');
  const code = `import sys\nfrom pxr import Sdf, Usd, UsdUtils\nUsd.Stage.Open(sys.argv[1]).Export(sys.argv[2])\nUsdUtils.CreateNewUsdzPackage(Sdf.AssetPath(sys.argv[2]), sys.argv[3])`;
  const r = spawnSync(usdPython, ['-c', code, usda, `${stem}.usdc`, `${stem}.usdz`], { encoding: 'utf8' });
  expect(r.status, r.stderr).toBe(0);
  return [`${stem}.usdc`, `${stem}.usdz`];
}

describe('our own USD exports read back', () => {
  it('the walk sample: skeleton and clip exact, from .usda, .usdc and .usdz', () => {
    const source = core.sample('walk').asset;
    const path = join(tmp, 'walk.usda');
    writeFileSync(path, usdaOfAsset(source, 0).bytes);
    for (const file of [path, ...crateAndPackage(path)]) {
      const back = load(read(file), file);
      expect(back.info.format).toBe('usd');
      compareAssets(source, back, file);
      back.dispose();
    }
    source.dispose();
  });

  it('a pre-roll point cache: every frame\'s points, as the first sample plus morph targets', () => {
    const tube = makeTube(core, { rings: 6, segments: 8 });
    const V = tube.positions.length / 3, frames = 5;
    const positions = new Float32Array(frames * V * 3);
    for (let f = 0; f < frames; f++)
      for (let v = 0; v < V; v++) for (let k = 0; k < 3; k++) positions[(f * V + v) * 3 + k] = tube.positions[3 * v + k] * (1 + 0.1 * f) + (k === 1 ? 0.05 * f : 0);
    const path = join(tmp, 'cache_ours.usda');
    writeFileSync(path, usdaOfPointCache({ name: 'tube', positions, triangles: tube.triangles, frames, fps: 24, start: 1001 }).bytes);
    const back = load(read(path), path);
    const m = back.mesh(0);
    expect(Array.from(m.indices)).toEqual(Array.from(tube.triangles));
    expect(back.info.clips.map((c) => [c.name, c.frames, c.fps])).toEqual([['tube', frames, 24]]);
    let worst = worstOf(m.positions, positions.subarray(0, 3 * V));
    expect(worst).toBe(0); // the first sample as written
    for (let f = 1; f < frames; f++) {
      const at = m.positions.map((p, i) => Math.fround(p + m.morphTargets[f - 1].deltas[i]));
      worst = Math.max(worst, worstOf(at, positions.subarray(f * V * 3, (f + 1) * V * 3)));
    }
    expect(worst).toBeLessThan(1e-6);
    expect(back.info.notes.join('\n')).toMatch(/point cache of 5 frames from time code 1001/);
    back.dispose();
  });

  it.skipIf(!hasData)('FBX files through USD: skinned meshes and blend shapes read back as they were written', () => {
    for (const file of ['fbx/ufbx_maya_game_sausage_7500_binary_wiggle.fbx', 'fbx/ufbx_maya_blend_shape_cube_7700_ascii.fbx', 'gltf/CesiumMan.glb']) {
      if (!existsSync(dataPath(file))) continue;
      const source = core.loadAsset(readData(file), file).asset;
      const path = join(tmp, file.replace(/\W/g, '_') + '.usda');
      const u = usdaOfAsset(source, 0);
      writeFileSync(path, u.bytes);
      const back = load(read(path), path);
      compareAssets(source, back, file);
      back.dispose();
      source.dispose();
    }
  });
});

// Ours from theirs: Z-up centimetres -> metres, +Y up.
const toModel = ([x, y, z]) => [0.01 * x, 0.01 * z, -0.01 * y];

// Clip 0 and mesh 0 against what UsdSkel computes (write_stages.py's skel_facts): joint world
// transforms at every frame (in metres and +Y up; ours keep unit-scale frames), the mesh's bind
// points and its skinned points at every frame.
function expectLikeUsdSkel(asset, expected) {
  expect(asset.info.clips[0].frames).toBe(expected.times.length);
  let worstT = 0, worstR = 0;
  expected.world.forEach((joints, f) => {
    const model = asset.modelMatrices(0, f);
    joints.forEach((rows, j) => {
      const at = 16 * j;
      worstT = Math.max(worstT, worstOf(Array.from(model.subarray(at + 12, at + 15)), toModel(rows[3])));
      for (let c = 0; c < 3; c++) {
        const axis = toModel(rows[c]).map((v) => v * 100);
        worstR = Math.max(worstR, worstOf(Array.from(model.subarray(at + 4 * c, at + 4 * c + 3)), axis));
      }
    });
  });
  expect(worstT, 'joint positions (m)').toBeLessThan(1e-5);
  expect(worstR, 'joint axes').toBeLessThan(1e-5);
  const m = asset.mesh(0);
  expect(m.indices.length / 3).toBe(expected.triangles);
  expect(worstOf(m.positions, expected.bindPoints.flatMap(toModel))).toBeLessThan(1e-6);
  let worstSkin = 0;
  expected.skinned.forEach((points, f) => {
    worstSkin = Math.max(worstSkin, worstOf(skinned(asset, f), points.flatMap(toModel)));
  });
  expect(worstSkin, 'skinned points (m)').toBeLessThan(1e-5);
  return { worstT, worstR, worstSkin };
}

describe('stages authored by usd-core', () => {
  for (const ext of ['usda', 'usdc', 'usdz']) {
    it(`a Blender-like UsdSkel stage (.${ext}): joints, frames, world transforms, skinned points`, () => {
      const expected = facts.skel;
      const asset = load(read(join(tmp, `skel.${ext}`)), `skel.${ext}`);
      const { info } = asset;
      expect(info.jointNames).toEqual(expected.names);
      expect(info.parents).toEqual([-1, 0, 1, 0, 3]);
      expect(info.clips[0].frames).toBe(expected.times.length);
      expect(info.clips[0].fps).toBe(24);
      expect(info.notes.join('\n')).toMatch(/units: the stage says 0\.01 m per unit/);
      expect(info.notes.join('\n')).toMatch(/up is \+Z/);
      expectLikeUsdSkel(asset, expected);
      const m = asset.mesh(0);
      // The sparse blend shape: a morph target with the offsets on its two points, weights per frame.
      const [target] = m.morphTargets;
      expect(target.name).toBe('smile');
      const dense = new Array(m.positions.length).fill(0);
      expected.smile.indices.forEach((v, k) => toModel(expected.smile.offsets[k]).forEach((d, c) => (dense[3 * v + c] = d)));
      expect(worstOf(target.deltas, dense)).toBeLessThan(1e-7);
      const [w] = info.clips[0].morphWeights;
      expect(worstOf(w.weights, expected.smileWeights)).toBeLessThan(1e-7);
      asset.dispose();
    });

    it(`a Houdini-like point cache (.${ext}): one frame per time code, world points exact`, () => {
      const expected = facts.cache;
      const asset = load(read(join(tmp, `cache.${ext}`)), `cache.${ext}`);
      expect(asset.info.jointNames).toEqual([]);
      expect(asset.info.clips.map((c) => [c.frames, c.fps])).toEqual([[expected.times.length, 24]]);
      const m = asset.mesh(0);
      let worst = 0;
      expected.points.forEach((points, f) => {
        const ours = f === 0 ? m.positions : m.positions.map((p, i) => Math.fround(p + m.morphTargets[f - 1].deltas[i]));
        worst = Math.max(worst, worstOf(ours, points.flat()));
      });
      expect(worst, 'points (m)').toBeLessThan(1e-6);
      asset.dispose();
    });
  }
});

// Linear blend skinning of mesh 0 at a frame of clip 0, flat #V*3.
const skinned = (asset, frame) => skinnedPoints(asset, 0, 0, frame).flat();

describe('composed and moving stages authored by usd-core', () => {
  // The skeleton and mesh come through the reference, /World's transform through the sublayer.
  // Not yet: the SkelAnimation (a child prim of the referencing SkelRoot, filled by a payload
  // or a reference) is not a SkelAnimation after TinyUSDZ 0.9.4's composition, so no clip.
  it('a .usdz whose root layer sublayers its layout and references the character: skeleton and mesh', () => {
    const asset = load(read(join(tmp, 'shot.usdz')), 'shot.usdz');
    expect(asset.info.jointNames).toEqual(facts.shot.names);
    expect(asset.info.parents).toEqual([-1, 0, 1, 0, 3]);
    expect(asset.info.notes.join('\n')).toMatch(/composition: sublayers, references and payloads composed from the package/);
    const m = asset.mesh(0);
    expect(m.indices.length / 3).toBe(facts.shot.triangles);
    expect(worstOf(m.positions, facts.shot.bindPoints.flatMap(toModel)), 'bind points (m)').toBeLessThan(1e-6);
    asset.dispose();
  });

  it('the same stage as a loose .usda: refused with the layers that were not loaded named', () => {
    const r = core.loadAsset(read(join(tmp, 'shot.usda')), 'shot.usda');
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(/^shot\.usda: USD: the stage has no Skeleton and no Mesh/);
    for (const layer of ['layout', 'char', 'anim']) expect(r.error).toMatch(new RegExp(`not loaded \\([^)]*${layer}\\.usda`));
    expect(r.error).toMatch(/a \.usdz package carries its layers/);
  });

  for (const ext of ['usda', 'usdc', 'usdz']) {
    it(`a SkelRoot moving with time-sampled xformOps, 48 time codes/s at 24 fps, two skeletons (.${ext})`, () => {
      const asset = load(read(join(tmp, `moving.${ext}`)), `moving.${ext}`);
      const notes = asset.info.notes.join('\n');
      expect(facts.moving.fps).toBe(24);
      expect(asset.info.clips[0].fps).toBe(facts.moving.fps);
      expect(notes).toMatch(/48 time codes per second, clips at the stage's 24 frames per second/);
      expect(notes).toMatch(/1 more Skeleton\(s\) not imported \(\/World\/Other\/Skel\): the first, \/World\/Char\/Skel/);
      expect(notes).toMatch(/prim transform is animated: baked into the root joint/);
      expectLikeUsdSkel(asset, facts.moving);
      // The point cache under a moving Xform: each frame's world points, one frame per 2 time codes.
      const cache = asset.info.meshes.findIndex((m) => m.name === 'Cloth');
      expect(cache).toBeGreaterThanOrEqual(0);
      const m = asset.mesh(cache);
      const expected = facts.movingCache;
      let worst = 0;
      expected.points.forEach((points, f) => {
        const ours = f === 0 ? m.positions : m.positions.map((p, i) => Math.fround(p + m.morphTargets[f - 1].deltas[i]));
        worst = Math.max(worst, worstOf(ours, points.flatMap(toModel)));
      });
      expect(m.morphTargets.length).toBe(expected.times.length - 1);
      expect(worst, 'moving cache points (m)').toBeLessThan(1e-6);
      asset.dispose();
    });
  }
});

describe('bad stages', () => {
  it('corrupt and truncated stages are refused with one line', () => {
    const skel = read(join(tmp, 'skel.usda')), crate = read(join(tmp, 'skel.usdc')), pack = read(join(tmp, 'skel.usdz'));
    const cases = {
      'cut.usda': skel.subarray(0, skel.length >> 1),
      'cut.usdc': crate.subarray(0, crate.length >> 1),
      'cut.usdz': pack.subarray(0, pack.length >> 1),
      'noise.usdc': new Uint8Array(4096).map((_, i) => (i * 2654435761) >>> 24),
      'header.usdc': crate.subarray(0, 88),
      'badindex.usda': new TextEncoder().encode(new TextDecoder().decode(skel).replace(/int\[\] faceVertexIndices = \[0,/, 'int[] faceVertexIndices = [9999,')),
      'nan.usda': new TextEncoder().encode(new TextDecoder().decode(skel).replace(/point3f\[\] points = \[\(([^,]+),/, 'point3f[] points = [(nan,')),
    };
    for (const [name, bytes] of Object.entries(cases)) {
      const r = core.loadAsset(bytes, name);
      expect(r.ok, name).toBe(false);
      expect(r.error, name).toMatch(new RegExp(`^${name.replace('.', '\\.')}: `));
      expect(r.error, name).not.toMatch(/\n/);
    }
    expect(core.loadAsset(cases['badindex.usda'], 'badindex.usda').error).toMatch(/face 0 uses point 9999 but the mesh has 35/);
    writeFileSync(join(tmp, 'cut.usdc'), cases['cut.usdc']);
    const info = rigless('info', join(tmp, 'cut.usdc'));
    expect(info.status).toBe(2);
    expect(info.stderr.trim().split('\n')).toHaveLength(1);
  });
});

describe('the CLI takes USD', () => {
  it('rigless info and convert read a usd-core stage', () => {
    const stage = join(tmp, 'skel.usdc');
    const info = rigless('info', stage);
    expect(info.status, info.stderr).toBe(0);
    expect(info.stdout).toMatch(/\(usd\)/);
    expect(info.stdout).toMatch(/joints: 5/);
    expect(info.stdout).toMatch(/Anim: 24 frames at 24 fps/);
    const glb = join(tmp, 'skel.glb');
    const r = rigless('convert', stage, glb);
    expect(r.status, r.stderr).toBe(0);
    const back = load(read(glb), 'skel.glb');
    const src = load(read(stage), 'skel.usdc');
    compareAssets(src, back, 'usdc -> glb');
    back.dispose();
    src.dispose();
  });
});

describe('adapt and preroll take USD', () => {
  it('rigless adapt reads our walk stage; preroll reads a point cache, --shot its second frame', () => {
    const walk = join(tmp, 'walk.usda');
    if (!existsSync(walk)) writeFileSync(walk, usdaOfAsset(core.sample('walk').asset, 0).bytes);
    const adapted = join(tmp, 'walk_stairs.glb');
    const a = rigless('adapt', walk, '--terrain', 'stairs', '--out', adapted);
    expect(a.status, a.stderr).toBe(0);
    expect(load(read(adapted), 'walk_stairs.glb').info.clips[0].frames).toBe(load(read(walk), 'walk.usda').info.clips[0].frames);
    const cache = join(tmp, 'cache.usdc'), out = join(tmp, 'preroll_cache.usda');
    const p = rigless('preroll', '--from', join(tmp, 'cache.usda'), '--to', cache, '--shot', cache, '--frames', '4', '--out', out);
    expect(p.status, p.stderr).toBe(0);
    const back = load(read(out), 'preroll_cache.usda');
    const m = back.mesh(0);
    const last = m.positions.map((v, i) => v + m.morphTargets[3].deltas[i]);
    expect(worstOf(last, facts.cache.points[0].flat()), 'the pre-roll ends on the shot\'s first frame').toBeLessThan(1e-5);
  });
});
