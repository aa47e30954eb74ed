// The crowd's bone texture layout and its ground-change test (web/views/crowd): packed poses
// against the core's own matrices, the texture layout against the GPU's limits, and the changed
// cells of an edited ground against where the edit is.
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { groundFromHeightField } from '../../wasm/js/terrain.mjs';
import { poseLayout } from '../../web/views/crowd/draw.mjs';
import { groundChange, strokesChanged } from '../../web/views/crowd/ground-change.mjs';
import { FLOATS_PER_BONE, packClip, poseAt } from '../../web/views/crowd/pose-pack.mjs';

describe('crowd pose texture', () => {
  it('packs every frame of sample:walk as world position + rotation that rebuild the core matrices', async () => {
    const core = await loadCore();
    const asset = core.sample('walk').asset;
    const J = asset.info.parents.length, F = asset.info.clips[0].frames;
    const pose = packClip(asset, 0);
    expect(pose.length).toBe(F * J * FLOATS_PER_BONE);
    let worst = 0;
    for (const f of [0, 17, 60, F - 1]) {
      const m = asset.modelMatrices(0, f);
      for (let j = 0; j < J; ++j) {
        const { p, q } = poseAt(pose, J, F, f, j);
        const rebuilt = new THREE.Matrix4().compose(new THREE.Vector3(...p), new THREE.Quaternion(...q), new THREE.Vector3(1, 1, 1)).elements;
        for (let k = 0; k < 16; ++k) worst = Math.max(worst, Math.abs(rebuilt[k] - m[j * 16 + k]));
      }
    }
    expect(worst).toBeLessThan(1e-5);
    // Between frames: positions lerp (the core's joints at f and f + 1 bracket it).
    const mid = poseAt(pose, J, F, 30.5, 0).p, a = asset.modelMatrices(0, 30), b = asset.modelMatrices(0, 31);
    for (let k = 0; k < 3; ++k) expect(mid[k]).toBeCloseTo((a[12 + k] + b[12 + k]) / 2, 5);
    asset.dispose();
  });

  it('lays 1,000 agents × 121 frames × 36 joints out within an 8192 texture, longer clips by frame stride', () => {
    const l = poseLayout(1000, 121, 36, 8192);
    expect(l).toMatchObject({ stride: 1, stored: 121 });
    expect(l.width * l.rows).toBeGreaterThanOrEqual(121 * 36 * 2);
    expect(l.width).toBeLessThanOrEqual(8192);
    expect(1000 * l.rows).toBeLessThanOrEqual(8192);
    const long = poseLayout(1000, 2000, 80, 16384);
    expect(long.stride).toBeGreaterThan(1);
    expect(1000 * long.rows * long.width).toBeLessThanOrEqual(16 * 2 ** 20);
    expect(long.stored).toBe(Math.floor(1999 / long.stride) + 1);
  });
});

describe('crowd ground change', () => {
  const field = (bump) => {
    const nx = 101, h = new Float32Array(nx * nx);
    if (bump) for (let iz = 60; iz <= 70; ++iz) for (let ix = 20; ix <= 30; ++ix) h[iz * nx + ix] = 0.1; // x 0…1, z 2…3
    return [h, nx, nx, -2, -4, 0.1, 0.1];
  };

  it('finds the cells where two grounds differ, and the boxes that cross them', async () => {
    const core = await loadCore();
    const before = groundFromHeightField(core, ...field(false)).ground, after = groundFromHeightField(core, ...field(true)).ground;
    const c = groundChange(before, after, { x0: -2, x1: 8, z0: -4, z1: 6 }, []);
    expect(c.cells).toBeGreaterThan(50); // ~1.2 m × 1.2 m of slopes and top at 10 cm cells
    expect(c.cells).toBeLessThan(250);
    expect(c.crosses({ x0: 0.4, x1: 0.6, z0: 2.4, z1: 2.6 })).toBe(true);
    expect(c.crosses({ x0: 3, x1: 5, z0: -3, z1: 5 })).toBe(false);
    expect(c.crosses({ x0: -2, x1: -0.5, z0: -4, z1: 6 })).toBe(false);
    expect(groundChange(before, before, { x0: -2, x1: 8, z0: -4, z1: 6 }, []).cells).toBe(0);
    before.dispose();
    after.dispose();
  });

  it('takes the strokes from the first difference on, and their discs as changed', () => {
    const s = (x) => ({ x, z: 0, radius: 0.5, strength: 0.1 });
    expect(strokesChanged([s(1), s(2)], [s(1), s(2), s(3)])).toEqual([s(3)]);
    expect(strokesChanged([s(1), s(2)], [s(1), s(5)])).toEqual([s(2), s(5)]);
    expect(strokesChanged([s(1)], [s(1)])).toEqual([]);
    const c = groundChange(null, null, { x0: -5, x1: 5, z0: -5, z1: 5 }, [s(3)]);
    expect(c.crosses({ x0: 2.8, x1: 3.2, z0: 0.3, z1: 0.4 })).toBe(true);
    expect(c.crosses({ x0: -5, x1: 2.3, z0: -5, z1: 5 })).toBe(false);
  });
});
