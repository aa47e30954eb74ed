// The walk view's brush (web/views/walk/painted-ground.mjs) on the real core: raise/lower add
// height, flatten and smooth blend toward the stroke centre's height / a local mean, strokes apply
// in order, and links written before the modes existed read the same.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { groundFromPreset } from '../../wasm/js/terrain.mjs';
import { paintedGround } from '../../web/views/walk/painted-ground.mjs';
import { strokeOf, validateTerrain } from '../../web/views/walk/terrain-state.mjs';
import { decodeHash, defaultState, encodeState } from '../../web/app/state.mjs';

let core, stairs, flat;
const B = { x0: -2, x1: 2, z0: -2, z1: 4 };
beforeAll(async () => {
  core = await loadCore();
  stairs = groundFromPreset(core, { kind: 'stairs', origin: [0, 0, 0], heading: 0, extent: 5, riser: 0.17, tread: 0.3, count: 8 }).ground;
  flat = groundFromPreset(core, { kind: 'flat', origin: [0, 0, 0], heading: 0, extent: 5 }).ground;
});
afterAll(() => [stairs, flat].forEach((g) => g.dispose()));

/** Heights of `ground` on a 1 cm line along z at x = 0 over [z0, z1] (metres). */
function profile(ground, z0, z1) {
  const n = Math.round((z1 - z0) / 0.01) + 1;
  const pts = new Float32Array(n * 3);
  for (let i = 0; i < n; ++i) pts[i * 3 + 2] = z0 + i * 0.01;
  const r = ground.project(pts, { above: 50, below: 50 });
  expect(Array.from(r.hit).every(Boolean)).toBe(true);
  return Array.from({ length: n }, (_, i) => r.points[i * 3 + 1]);
}
const range = (h) => Math.max(...h) - Math.min(...h);
const maxSlope = (h) => Math.max(...h.slice(1).map((y, i) => Math.abs(y - h[i]) / 0.01));
function painted(base, strokes) {
  const r = paintedGround(core, base, strokes, B, 400);
  expect(r.ok).toBe(true);
  return r.ground;
}

describe('brush modes', () => {
  // The stairs climb along +z from the origin: find a stretch of a few risers.
  const centre = { x: 0, z: 0.9 };

  it('flatten brings the heights under the brush toward the centre height', () => {
    const before = profile(stairs, centre.z - 0.2, centre.z + 0.2);
    expect(range(before)).toBeGreaterThan(0.1); // the brush is over risers
    const g = painted(stairs, [{ ...centre, radius: 0.5, strength: 1, mode: 'flatten' }]);
    const after = profile(g, centre.z - 0.2, centre.z + 0.2);
    // Falloff at 0.2 of a 0.5 radius: (1 - 0.16)^2 = 0.71 of the way at the edge of the probe.
    expect(range(after)).toBeLessThan(range(before) * 0.4);
    const c = profile(stairs, centre.z, centre.z)[0];
    expect(profile(g, centre.z, centre.z)[0]).toBeCloseTo(c, 2);
    // Beyond the radius nothing moves.
    expect(profile(g, 2.5, 3)).toEqual(profile(stairs, 2.5, 3).map((y) => expect.closeTo(y, 2)));
    g.dispose();
  });

  it('smooth lowers the steepest slope under the brush and keeps the mean height', () => {
    const before = profile(stairs, centre.z - 0.15, centre.z + 0.15);
    const g = painted(stairs, [{ ...centre, radius: 0.6, strength: 1, mode: 'smooth' }]);
    const after = profile(g, centre.z - 0.15, centre.z + 0.15);
    expect(maxSlope(before)).toBeGreaterThan(2); // a riser: 0.17 m over a cell
    expect(maxSlope(after)).toBeLessThan(maxSlope(before) / 2);
    const mean = (h) => h.reduce((a, b) => a + b, 0) / h.length;
    expect(Math.abs(mean(after) - mean(before))).toBeLessThan(0.03);
    g.dispose();
  });

  it('strokes apply in order: a flatten after a raise levels the bump, before it does nothing', () => {
    const raise = { x: 0, z: 1, radius: 0.6, strength: 0.2 };
    const level = { x: 0, z: 1.5, radius: 0.6, strength: 1, mode: 'flatten' }; // centre on flat ground past the bump
    const bump = profile(painted(flat, [raise]), 1, 1)[0];
    expect(bump).toBeCloseTo(0.2, 2);
    const first = painted(flat, [level, raise]), then = painted(flat, [raise, level]);
    expect(profile(first, 1, 1)[0]).toBeCloseTo(0.2, 2); // flattening flat ground changes nothing
    expect(profile(then, 1.3, 1.3)[0]).toBeLessThan(profile(first, 1.3, 1.3)[0] - 0.05); // pulled toward 0
    [first, then].forEach((g) => g.dispose());
  });

  it('lower is a negative additive stroke; smooth and flatten dabs carry their mode', () => {
    const b = { radius: 0.4, strength: 0.1 };
    expect(strokeOf({ ...b, mode: 'lower' }, 1, 2)).toEqual({ x: 1, z: 2, radius: 0.4, strength: -0.1 });
    expect(strokeOf({ ...b, mode: 'raise' }, 1, 2)).toEqual({ x: 1, z: 2, radius: 0.4, strength: 0.1 });
    expect(strokeOf({ ...b, mode: 'flatten' }, 1, 2)).toEqual({ x: 1, z: 2, radius: 0.4, strength: 0.1, mode: 'flatten' });
  });

  it('old links (strokes without a mode) read the same; bad modes are dropped', () => {
    const old = { x: 0.5, z: 1, radius: 0.4, strength: -0.08 };
    const s = defaultState();
    const hash = encodeState({ ...s, terrain: { ...s.terrain, strokes: [old], brush: { mode: 'lower', radius: 0.4, strength: 0.08 } } });
    const back = decodeHash(hash);
    expect(back.problems).toEqual([]);
    expect(back.state.terrain.strokes).toEqual([old]);
    expect('mode' in back.state.terrain.strokes[0]).toBe(false);
    const modes = validateTerrain({ strokes: [{ ...old, strength: 0.5, mode: 'smooth' }, { ...old, mode: 'flatten' }, { ...old, mode: 'melt' }], brush: { mode: 'flatten' } });
    expect(modes.terrain.strokes).toEqual([{ ...old, strength: 0.5, mode: 'smooth' }]); // a negative fraction is bad too
    expect(modes.terrain.brush.mode).toBe('flatten');
    expect(modes.problems.join()).toContain('2 bad or extra brush strokes');
  });
});
