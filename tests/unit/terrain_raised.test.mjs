// Crowd agents (placeClip) adapted where they stand: a start over raised ground (mid-stairs, a
// raised flat OBJ), stairs crossed at a slant, and one of the crowd benchmark's bumps agents.
// Each case failed before the fix it names; the figures are the issue's own targets.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { placeClip } from '../../wasm/js/crowd/place.mjs';
import { adapt, groundFromAsset, groundFromPreset } from '../../wasm/js/terrain.mjs';
import { hasData, readData } from './data.mjs';

const enc = (s) => new TextEncoder().encode(s);
const stairs = { kind: 'stairs', origin: [0, 0, 0], heading: 0, riser: 0.17, tread: 0.3, count: 10 };
let core, walk;

/** The placed walk adapted to `ground`: { report, asset } (disposed by the caller). */
function placedAdapt(input, ground, placement) {
  const placed = placeClip(core, input, placement);
  expect(placed.ok).toBe(true);
  const r = adapt(core, placed.asset, ground);
  placed.asset.dispose();
  expect(r.ok).toBe(true);
  return r;
}

/** Lowest joint height of the clip at frame f (m). */
function lowestJoint(asset, f) {
  const p = asset.modelPositions(0), J = asset.info.jointNames.length;
  let y = Infinity;
  for (let j = 0; j < J; j++) y = Math.min(y, p[3 * (f * J + j) + 1]);
  return y;
}

function expectIssueFigures(m) {
  expect(m.maxSink).toBeLessThan(0.01);
  expect(m.maxContactError).toBeLessThan(0.01);
  expect(m.maxDrift).toBeLessThan(0.005);
  expect(m.rootAccelOutput).toBeLessThanOrEqual(m.rootAccelInput + 0.01);
}

describe('adapt: placed agents on raised ground and slanted stairs (sample walk)', () => {
  beforeAll(async () => {
    core = await loadCore();
    walk = core.sample('walk').asset;
  });

  it('a walk placed mid-stairs is lifted onto its tread from the first frame (root projection starts from the hips)', () => {
    const { ground } = groundFromPreset(core, stairs);
    // Hips start over tread 4 (z 0.9..1.2, 0.68 m up): before the fix the root stayed at 0, inside the stairs (sink 0.44 m).
    const r = placedAdapt(walk, ground, { x: 0, z: 1.05, heading: 0 });
    const { rootOffset, metrics, firstFrame } = r.report;
    expect(rootOffset[firstFrame]).toBeGreaterThan(0.68 - 0.01);
    expect(lowestJoint(r.asset, firstFrame)).toBeGreaterThan(0.68 - 0.01);
    expectIssueFigures(metrics);
    r.asset.dispose();
    ground.dispose();
  });

  it('over a raised flat OBJ ground 0.3 m up and a flat ground 0.5 m up the root keeps that height on every frame', () => {
    const obj = 'v -20 0.3 -20\nv 20 0.3 -20\nv 20 0.3 20\nv -20 0.3 20\nf 1 4 3 2\n';
    const a = core.loadAsset(enc(obj), 'raised.obj', { unitScale: 1 });
    expect(a.ok).toBe(true);
    const grounds = [[groundFromAsset(core, a.asset, 'raised.obj').ground, 0.3], [groundFromPreset(core, { kind: 'flat', origin: [0, 0.5, 0] }).ground, 0.5]];
    a.asset.dispose();
    for (const [ground, height] of grounds) {
      const r = placedAdapt(walk, ground, { x: 1, z: -2, heading: 30 });
      for (const o of r.report.rootOffset) expect(Math.abs(o - height)).toBeLessThan(0.002);
      expect(lowestJoint(r.asset, 0)).toBeGreaterThan(height - 0.01);
      expectIssueFigures(r.report.metrics);
      r.asset.dispose();
      ground.dispose();
    }
  });

  it('stairs crossed 20-45° off their axis: no foot joint inside a step (a toe lifting off just before a riser)', () => {
    const { ground } = groundFromPreset(core, stairs);
    // The worst of 360 starts (z -2..-0.5, headings ±20..45°): before, 13-14.5 cm sink.
    const starts = [[-0.85, 30], [-1.75, 20], [-1.05, -45], [-0.95, 45], [-1.6, -35], [-1.35, -45]];
    for (const [z, heading] of starts) {
      const r = placedAdapt(walk, ground, { x: 0.3, z, heading });
      const m = r.report.metrics;
      expect(m.maxSink).toBeLessThan(0.01);
      expect(m.maxContactError).toBeLessThan(0.01);
      expect(m.maxDrift).toBeLessThan(0.005);
      expect(m.rootAccelOutput).toBeLessThanOrEqual(m.rootAccelInput + 0.01);
      r.asset.dispose();
    }
    ground.dispose();
  });

  it('stairs crossed 20-45° off their axis, swept: no step in the root height on any start (hip drops ramped ahead of time)', () => {
    const { ground } = groundFromPreset(core, stairs);
    // The sweep of the case above, every 0.15 m of z (-2..-0.65) and every 5° (±20..45°): 120 of its
    // 360 starts. Before the hips ramped their drop in ahead of time (two box averages of the needed
    // drop, then a per-frame projection at the stretch limit) 43 of the 360 exceeded the target, by up
    // to +1.54 cm/frame² (14 of these 120, by up to +1.50).
    let worst = -Infinity;
    for (let k = 0; k < 10; k++)
      for (const heading of [20, 25, 30, 35, 40, 45, -20, -25, -30, -35, -40, -45]) {
        const r = placedAdapt(walk, ground, { x: 0.3, z: -2 + 0.15 * k, heading });
        const m = r.report.metrics;
        worst = Math.max(worst, m.rootAccelOutput - m.rootAccelInput);
        expect(m.maxSink).toBeLessThan(0.01);
        expect(m.boneScaleMax).toBeLessThanOrEqual(r.report.params.stretchMax + 1e-4);
        r.asset.dispose();
      }
    expect(worst).toBeLessThanOrEqual(0.01);
    ground.dispose();
  });

  it('a foot with one point down keeps its heading (placed at 0,0 the flat walk drifted 25 cm before)', () => {
    const { ground } = groundFromPreset(core, { kind: 'flat' });
    const r = placedAdapt(walk, ground, { x: 0, z: 0, heading: 0 });
    expectIssueFigures(r.report.metrics);
    r.asset.dispose();
    ground.dispose();
  });
});

describe.skipIf(!hasData)('adapt: crowd benchmark agent 566 over bumps (CMU 02_01)', () => {
  it('drifts under 1 cm over every contact and sinks under 1 cm (24 cm drift before)', async () => {
    core ??= await loadCore();
    const file = 'mocap/cmu_02_01_walk.bvh';
    const input = core.loadAsset(readData(file), file).asset;
    // tests/bench/cases/crowd.mjs: agent 566 = row 14, column 6 of the grid, same ground.
    const { ground } = groundFromPreset(core, { kind: 'bumps', origin: [0, 0, 0], heading: 0, extent: 28, amplitude: 0.05, wavelength: 1, spacing: 0.1 });
    const [i, j] = [6, 14];
    const r = placedAdapt(input, ground, { x: -22 + 1.1 * i, z: 3 + 0.9 * j, heading: (i * 37 + j * 101) % 360, offset: (i * 7 + j * 13) % 24, frames: 240 });
    const m = r.report.metrics;
    expect(m.maxDrift).toBeLessThan(0.01);
    expect(m.maxSink).toBeLessThan(0.01);
    for (const a of [r.asset, input, ground]) a.dispose();
  });
});

describe.skipIf(!hasData)('adapt: crowd benchmark agents 974 and 517 over bumps (CMU 02_01)', () => {
  it('no foot joint sinks 1 cm beyond its own dip: a heel strike FABRIK left short is finished by two-bone IK (2.45 / 2.68 cm before)', async () => {
    core ??= await loadCore();
    const file = 'mocap/cmu_02_01_walk.bvh';
    const input = core.loadAsset(readData(file), file).asset;
    // The worst sinking agents of tests/bench/cases/crowd.mjs (row j, column i of its grid): from a
    // nearly straight input leg FABRIK's 32 iterations left the ankle 1-2.7 cm below its target.
    const { ground } = groundFromPreset(core, { kind: 'bumps', origin: [0, 0, 0], heading: 0, extent: 28, amplitude: 0.05, wavelength: 1, spacing: 0.1 });
    for (const [i, j] of [[14, 24], [37, 12]]) {
      const r = placedAdapt(input, ground, { x: -22 + 1.1 * i, z: 3 + 0.9 * j, heading: (i * 37 + j * 101) % 360, offset: (i * 7 + j * 13) % 24, frames: 240 });
      const m = r.report.metrics;
      expect(m.maxSink).toBeLessThan(0.01);
      expect(m.maxDrift).toBeLessThan(0.015);
      expect(m.boneScaleMax).toBeLessThanOrEqual(r.report.params.stretchMax + 1e-4);
      expect(m.minKneeAgreement).toBeGreaterThan(0.9);
      r.asset.dispose();
    }
    for (const a of [input, ground]) a.dispose();
  });
});
