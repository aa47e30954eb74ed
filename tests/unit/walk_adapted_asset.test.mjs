// The walk view's adapted result without a file read back (web/views/walk/adapt-job.mjs
// adaptedAsset): the adapted clip's local transforms put on the page's own asset of the input pose
// exactly what the core's adapted asset poses, and bad arrays are error values naming the clip.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { adapt } from '../../wasm/js/terrain.mjs';
import { adaptWalk, adaptedAsset, buildGround } from '../../web/views/walk/adapt-job.mjs';
import { defaultTerrain } from '../../web/views/walk/terrain-state.mjs';
import { hasData, readData } from './data.mjs';

let core, walk, walkAdapted;
beforeAll(async () => {
  core = await loadCore();
  walk = core.sample('walk').asset;
  walkAdapted = adapted(walk);
});
afterAll(() => {
  walk?.dispose();
  walkAdapted?.direct.dispose();
});

/** Input asset, the core's adapted asset and adaptWalk's result on the default terrain (stairs up). */
function adapted(input) {
  const terrain = defaultTerrain();
  const g = buildGround(core, input, 0, terrain, null);
  const direct = adapt(core, input, g.ground, { clip: 0 });
  g.ground.dispose();
  const job = adaptWalk(core, input, { clip: 0, terrain, params: {} }, null);
  expect(direct.ok && job.ok).toBe(true);
  return { direct: direct.asset, job };
}

function expectSamePoses(a, b) {
  const frames = a.info.clips[0].frames;
  expect(b.info.clips.map(({ name, fps, frames }) => ({ name, fps, frames }))).toEqual(a.info.clips.map(({ name, fps, frames }) => ({ name, fps, frames })));
  expect(b.info.jointNames).toEqual(a.info.jointNames);
  for (let f = 0; f <= frames - 1; f += 0.37) expect(b.modelMatrices(0, f)).toEqual(a.modelMatrices(0, f));
  expect(b.modelPositions(0)).toEqual(a.modelPositions(0));
}

describe('walk view adapted asset', () => {
  it('the sample walk (skinned mesh): the same poses and mesh as the core\'s adapted asset, to the bit', () => {
    const { direct, job } = walkAdapted;
    expect(job.local.length).toBe(walk.info.clips[0].frames * walk.info.jointNames.length * 10);
    const r = adaptedAsset(core, walk, 0, job.local);
    expect(r.ok).toBe(true);
    expectSamePoses(direct, r.asset);
    expect(r.asset.mesh(0)).toEqual(direct.mesh(0));
    r.asset.dispose();
  });

  it.skipIf(!hasData)('CMU 02_01 (BVH in CMU units): the same poses as the core\'s adapted asset', () => {
    const input = core.loadAsset(readData('mocap/cmu_02_01_walk.bvh'), 'cmu_02_01_walk.bvh').asset;
    const { direct, job } = adapted(input);
    const r = adaptedAsset(core, input, 0, job.local);
    expect(r.ok).toBe(true);
    expectSamePoses(direct, r.asset);
    for (const a of [input, direct, r.asset]) a.dispose();
  });

  it('arrays of the wrong size, a missing clip or a non-finite value: an error naming the clip', () => {
    const { job } = walkAdapted;
    expect(adaptedAsset(core, walk, 0, job.local.subarray(10))).toEqual({ ok: false, error: expect.stringMatching(/^clip 'walk': \d+ local values, expected \d+/) });
    expect(adaptedAsset(core, walk, 1, job.local)).toEqual({ ok: false, error: 'clip 1 does not exist (the asset has 1)' });
    const broken = job.local.slice();
    broken[12 * walk.info.jointNames.length * 10 + 1] = NaN;
    expect(adaptedAsset(core, walk, 0, broken)).toEqual({ ok: false, error: "clip 'walk' frame 12 joint 'Hips' has a non-finite value" });
  });
});
