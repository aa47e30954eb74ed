// A crowd agent is its clip moved and turned (src/terrain/place_clip.h): its adaptation must not
// depend on where it stands. The crowd benchmark's worst agent (index 970 of tests/bench/cases/
// crowd.mjs: the CMU walk at x -11, z 24.6, heading 274°, 22 frames late, 240 frames) drifted
// 0.38 m over a contact while the same clip at the origin drifts a few millimetres: its tilted
// capture floor was pivoted on the model origin, 25 m away, and stood 0.58 m off under it.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { placeClip } from '../../wasm/js/crowd/place.mjs';
import { adapt, analyse, groundFromPreset } from '../../wasm/js/terrain.mjs';
import { hasData, readData } from './data.mjs';

const file = 'mocap/cmu_02_01_walk.bvh';
let core, input;
beforeAll(async () => {
  core = await loadCore();
  if (!hasData) return;
  const r = core.loadAsset(readData(file), file);
  if (!r.ok) throw new Error(r.error);
  input = r.asset;
});
afterAll(() => input?.dispose());

const place = (placement) => {
  const r = placeClip(core, input, { frames: 240, ...placement });
  if (!r.ok) throw new Error(r.error);
  return r.asset;
};
const floorUnder = (floor, [x, z]) =>
  floor.slopeX * (x - floor.pivotX) + floor.slopeZ * (z - floor.pivotZ) + floor.offset;

describe('an agent placed far from the origin', () => {
  it.skipIf(!hasData)('keeps its capture floor and clearances: the floor under the start is the same', () => {
    const near = place({ x: 0, z: 0, heading: 274, offset: 22 });
    const far = place({ x: -11, z: 24.6, heading: 274, offset: 22 });
    const a = analyse(core, near), b = analyse(core, far);
    expect(a.ok && b.ok).toBe(true);
    expect(b.floor.slopeX).toBeCloseTo(a.floor.slopeX, 4);
    expect(b.floor.slopeZ).toBeCloseTo(a.floor.slopeZ, 4);
    for (const [i, p] of b.points.entries()) expect(p.clearance).toBeCloseTo(a.points[i].clearance, 4);
    // The same walk moved by (-11, 24.6): the floor under its start stays within 1 mm.
    expect(Math.abs(floorUnder(b.floor, [-11, 24.6]) - floorUnder(a.floor, [0, 0]))).toBeLessThan(1e-3);
    near.dispose();
    far.dispose();
  });

  it.skipIf(!hasData)('crowd agent 970 over the 627k-triangle bumps: feet hold within 1 cm over their contacts', () => {
    const { ground } = groundFromPreset(core, { kind: 'bumps', origin: [0, 0, 0], heading: 0, extent: 28, amplitude: 0.05, wavelength: 1, spacing: 0.1 });
    const agent = place({ x: -11, z: 24.6, heading: 274, offset: 22 });
    const r = adapt(core, agent, ground);
    expect(r.ok).toBe(true);
    const m = r.report.metrics;
    expect(m.maxDrift).toBeLessThan(0.01);
    expect(m.maxContactError).toBeLessThan(0.01);
    expect(Math.max(...r.report.rootOffset.map(Math.abs))).toBeLessThan(0.1); // bumps are 5 cm high
    r.asset.dispose();
    agent.dispose();
    ground.dispose();
  });
});
