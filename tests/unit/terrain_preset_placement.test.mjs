// A preset is laid along the walk the adaptation makes of the clip (src/terrain/placement.h): at
// the height of the same capture floor and ahead of the same path. An in-place cycle (CesiumMan
// walks on the spot) is walked forward by the adaptation first; laying its stairs from the
// unwalked clip put them on a floor fitted to sliding feet (a 26% tilt) and 21-28 cm above the
// file's floor, where the figure starts.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { adapt, analyse, groundFromPreset, placePreset } from '../../wasm/js/terrain.mjs';
import { hasData, readData } from './data.mjs';

let core;
const assets = [];
beforeAll(async () => {
  core = await loadCore();
});
afterAll(() => assets.forEach((a) => a.dispose()));

const load = (file) => {
  const r = file.startsWith('sample:') ? core.sample(file.slice(7)) : core.loadAsset(readData(file), file);
  if (!r.ok) throw new Error(r.error);
  assets.push(r.asset);
  return r.asset;
};
const floorUnder = (floor, [x, , z]) => floor.slopeX * (x - floor.pivotX) + floor.slopeZ * (z - floor.pivotZ) + floor.offset;
const stairs = { kind: 'stairs', riser: 0.17, tread: 0.3, count: 8 };

describe('a preset laid along the walk', () => {
  for (const file of ['sample:walk', 'gltf/CesiumMan.glb', 'mocap/cmu_02_01_walk.bvh']) {
    it.skipIf(!hasData && !file.startsWith('sample:'))(`${file}: on the adaptation's capture floor, ahead along its path`, () => {
      const asset = load(file);
      const placed = placePreset(core, asset, stairs, { ahead: 0.8 });
      expect(placed.ok, placed.error).toBe(true);
      const { ground } = groundFromPreset(core, { ...placed.preset, kind: 'flat', extent: 20 });
      const r = adapt(core, asset, ground);
      ground.dispose();
      expect(r.ok, r.error).toBe(true);
      r.asset.dispose();
      const { floor, forwardVelocity } = r.report;
      const { origin, heading } = placed.preset;
      expect(Math.abs(origin[1] - floorUnder(floor, origin))).toBeLessThan(1e-3);
      expect(Math.abs(floor.slopeX) + Math.abs(floor.slopeZ)).toBeLessThan(0.05); // real capture floors tilt by a few percent
      const walked = Math.hypot(forwardVelocity[0], forwardVelocity[2]);
      if (walked > 0) expect(Math.abs(heading - Math.atan2(forwardVelocity[0], forwardVelocity[2]))).toBeLessThan(0.2);
      // The analysis the page shows and tags by is the adaptation's too.
      const an = analyse(core, asset);
      expect(an.floor).toEqual(floor);
      expect(an.points.some((p) => p.ranges.length > 0)).toBe(true);
    });
  }
});
