// Round trips through our GLB writer: every GLB passes the Khronos validator with no error,
// loads in three.js's GLTFLoader with the same bones and durations, and re-imports to the same
// joints and model-space joint positions on every frame of every clip (within 1e-4 m).
import { describe, expect, it } from 'vitest';
import { validateBytes } from 'gltf-validator';
import { loadCore } from '../../wasm/js/core.mjs';
import { bvhFiles, gltfFiles, hasData, readData } from './data.mjs';
import { threeLoad } from './gltf_fixtures.mjs';

const core = await loadCore();

function load(bytes, name) {
  const r = core.loadAsset(bytes, name);
  if (!r.ok) throw new Error(r.error);
  return r.asset;
}

function exportGlb(asset, clip = -1) {
  const r = asset.export('glb', clip);
  if (!r.ok) throw new Error(r.error);
  return r.bytes;
}

async function expectValid(bytes) {
  const report = await validateBytes(bytes, { maxIssues: 50 });
  const errors = report.issues.messages.filter((m) => m.severity === 0).map((m) => `${m.code} ${m.pointer}: ${m.message}`);
  expect(errors).toEqual([]);
  expect(report.issues.numErrors).toBe(0);
}

async function expectThreeAgrees(bytes, asset, clips = asset.info.clips) {
  const gltf = await threeLoad(bytes);
  let bones = 0;
  gltf.scene.traverse((o) => (bones += o.isBone ? 1 : 0));
  expect(bones).toBe(asset.info.jointNames.length);
  expect(gltf.animations.map((a) => a.name)).toEqual(clips.map((c) => c.name));
  gltf.animations.forEach((a, k) => expect(Math.abs(a.duration - clips[k].duration)).toBeLessThan(1e-4));
}

// Largest model-space joint position difference over every frame of every clip.
function worstPositionError(a, b) {
  let worst = 0;
  a.info.clips.forEach((_, k) => {
    const pa = a.modelPositions(k), pb = b.modelPositions(k);
    expect(pb.length).toBe(pa.length);
    for (let i = 0; i < pa.length; ++i) worst = Math.max(worst, Math.abs(pa[i] - pb[i]));
  });
  return worst;
}

function expectSameModel(original, again) {
  const a = original.info, b = again.info;
  expect(b.jointNames).toEqual(a.jointNames);
  expect(b.parents).toEqual(a.parents);
  expect(b.clips.map((c) => [c.name, c.frames])).toEqual(a.clips.map((c) => [c.name, c.frames]));
  b.clips.forEach((c, k) => expect(c.fps).toBeCloseTo(a.clips[k].fps, 3));
  expect(b.meshes).toEqual(a.meshes);
}

// The BVH importer is written separately; until it reads the CMU files these tests say so and skip.
const bvhProbe = hasData ? core.loadAsset(readData(bvhFiles[0]), bvhFiles[0]) : { ok: false };
const bvhWorks = bvhProbe.ok;
if (bvhProbe.ok) bvhProbe.asset.dispose();
else if (hasData) console.warn(`\n*** BVH import not working yet (${bvhProbe.error}): BVH round trips are SKIPPED ***\n`);

describe.skipIf(!hasData || !bvhWorks)('BVH → GLB → re-import', () => {
  for (const file of bvhFiles) {
    it(`${file}: same joints and positions on every frame, valid GLB, three.js agrees`, async () => {
      const original = load(readData(file), file);
      const glb = exportGlb(original);
      await expectValid(glb);
      const again = load(glb, 'again.glb');
      expectSameModel(original, again);
      expect(worstPositionError(original, again)).toBeLessThan(1e-4);
      await expectThreeAgrees(glb, original);
      original.dispose();
      again.dispose();
    });
  }
});

describe.skipIf(!hasData)('glTF/GLB → GLB → re-import', () => {
  for (const file of gltfFiles) {
    it(`${file}: same joints, meshes and positions on every frame, valid GLB, three.js agrees`, async () => {
      const original = load(readData(file), file);
      const glb = exportGlb(original);
      await expectValid(glb);
      const again = load(glb, 'again.glb');
      expectSameModel(original, again);
      expect(worstPositionError(original, again)).toBeLessThan(1e-4);
      // skin weights and bind matrices survive as written
      original.info.meshes.forEach((_, k) => {
        const m0 = original.mesh(k), m1 = again.mesh(k);
        expect(Array.from(m1.skinJoints)).toEqual(Array.from(m0.skinJoints).map((j, i) => (m0.skinWeights[i] > 0 ? j : 0)));
        let w = 0, ibm = 0;
        m0.skinWeights.forEach((x, i) => (w = Math.max(w, Math.abs(x - m1.skinWeights[i]))));
        m0.inverseBind.forEach((x, i) => (ibm = Math.max(ibm, Math.abs(x - m1.inverseBind[i]))));
        expect(w).toBeLessThan(1e-6);
        expect(ibm).toBeLessThan(1e-6);
      });
      await expectThreeAgrees(glb, original);
      original.dispose();
      again.dispose();
    });
  }

  it('one clip by index: the GLB holds only that animation', async () => {
    const robot = load(readData('gltf/Quaternius_robot.glb'), 'robot.glb');
    const k = robot.info.clips.findIndex((c) => c.name === 'Robot_Walking');
    const glb = exportGlb(robot, k);
    await expectValid(glb);
    const again = load(glb, 'walk.glb');
    expect(again.info.clips.map((c) => c.name)).toEqual(['Robot_Walking']);
    const a = robot.modelPositions(k), b = again.modelPositions(0);
    expect(b.length).toBe(a.length);
    expect(Math.max(...a.map((x, i) => Math.abs(x - b[i])))).toBeLessThan(1e-4);
    await expectThreeAgrees(glb, again);
    expect(robot.export('glb', 14).ok).toBe(false);
    robot.dispose();
    again.dispose();
  });
});

describe('built-in samples → GLB', () => {
  for (const name of core.sampleNames()) {
    const probe = core.sample(name);
    if (probe.ok) probe.asset.dispose();
    else console.warn(`\n*** sample '${name}' is not available yet (${probe.error}): its GLB round trip is SKIPPED ***\n`);
    it.skipIf(!probe.ok)(`${name}: valid GLB that re-imports to the same joints and positions`, async () => {
      const original = core.sample(name).asset;
      const glb = exportGlb(original);
      await expectValid(glb);
      const again = load(glb, `${name}.glb`);
      expect(again.info.jointNames).toEqual(original.info.jointNames);
      expect(worstPositionError(original, again)).toBeLessThan(1e-4);
      await expectThreeAgrees(glb, original);
      original.dispose();
      again.dispose();
    });
  }
});
