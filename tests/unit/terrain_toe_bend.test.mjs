// The toe bend (wasm/src/terrain/toe_bend.cpp): heel and ball set the foot, the toe joint (the
// ball joint of a heel/ball/toe foot) turns on its own so the toe tip rests on its own contact
// height, within 30° beyond the input's toe or the rest pose's (a toe the capture curls into the
// floor may be straightened); away from its contacts the toe is the input's.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { adapt, groundFromPreset, placePreset } from '../../wasm/js/terrain.mjs';
import { hasData, readData } from './data.mjs';

const bumps = { kind: 'bumps', amplitude: 0.05, wavelength: 1 };
let core;

/** Angle (rad) between the local rotations of joint j at frame f in two clipLocal arrays. */
function turn(a, b, J, f, j) {
  const o = 10 * (f * J + j) + 3;
  const dot = Math.abs(a[o] * b[o] + a[o + 1] * b[o + 1] + a[o + 2] * b[o + 2] + a[o + 3] * b[o + 3]);
  return 2 * Math.acos(Math.min(1, dot));
}

/** Adapts `input` over bumps laid along its walk; per toe point: bend per frame, tip error in contact. */
function toeFigures(input) {
  const placed = placePreset(core, input, bumps, { ahead: 1 });
  const { ground } = groundFromPreset(core, placed.preset);
  const r = adapt(core, input, ground);
  expect(r.ok).toBe(true);
  const names = input.info.jointNames, J = names.length;
  const frames = input.info.clips[0].frames;
  const lin = input.clipLocal(0), lout = r.asset.clipLocal(0), pos = r.asset.modelPositions(0);
  const toes = r.report.points.filter((p) => p.role === 'toe').map((toe) => {
    const tip = names.indexOf(toe.joint), ball = names.indexOf(r.report.points.find((p) => p.leg === toe.leg && p.role === 'ball').joint);
    const bend = Array.from({ length: frames }, (_, f) => turn(lin, lout, J, f, ball));
    const down = new Uint8Array(frames);
    for (const [a, b] of toe.ranges) down.fill(1, a, b + 1);
    let error = 0;
    for (let f = 0; f < frames; f++) {
      if (!down[f]) continue;
      const p = pos.slice(3 * (f * J + tip), 3 * (f * J + tip) + 3);
      error = Math.max(error, Math.abs(p[1] - ground.project(p).points[1] - toe.clearance));
    }
    // Frames more than the blend window (8) from every contact of the toe.
    const far = bend.filter((_, f) => !down.slice(Math.max(0, f - 8), f + 9).some(Boolean));
    return { bend, error, far, tipTurn: Math.max(...Array.from({ length: frames }, (_, f) => turn(lin, lout, J, f, tip))) };
  });
  r.asset.dispose();
  ground.dispose();
  return toes;
}

describe('toe bend', () => {
  beforeAll(async () => {
    core = await loadCore();
  });

  it('sample walk on bumps: the toe tip rests within 3 mm of its clearance, the toe bends under 30°', () => {
    const walk = core.sample('walk').asset;
    const toes = toeFigures(walk);
    expect(toes.length).toBe(2);
    for (const t of toes) {
      expect(t.error).toBeLessThan(0.003);
      expect(Math.max(...t.bend)).toBeLessThanOrEqual((30 * Math.PI) / 180 + 1e-3);
      expect(Math.max(...t.bend)).toBeGreaterThan((1 * Math.PI) / 180); // it does bend on curved ground
      expect(t.tipTurn).toBeLessThan(1e-3); // the tip's own joint keeps its local rotation
    }
    walk.dispose();
  });

  it.skipIf(!hasData)('CMU 02_01 walk on bumps: the toe tip rests within 3 mm of its clearance, bend under 30°, only near its contacts', () => {
    const input = core.loadAsset(readData('mocap/cmu_02_01_walk.bvh'), 'cmu_02_01_walk.bvh').asset;
    const toes = toeFigures(input);
    expect(toes.length).toBe(2);
    for (const t of toes) {
      expect(t.error).toBeLessThan(0.003);
      expect(Math.max(...t.bend)).toBeLessThanOrEqual((30 * Math.PI) / 180 + 1e-3);
      expect(t.far.length).toBeGreaterThan(10);
      expect(Math.max(...t.far)).toBeLessThan(1e-3); // the input's toe away from its contacts (0.06°: acos of a float32 dot near 1)
    }
    input.dispose();
  });

  it.skipIf(!hasData)('CMU 131_01 on bumps: toe tips the capture curls 3-6 cm into the floor rest on their clearance', () => {
    // Left tip frames 385-439 and right tip 0-60 sit 2.7-5.9 cm under their clearance in the input:
    // a bend limited to 30° of the input's left them up to 2.2 cm under (3.3 cm on bumps).
    const input = core.loadAsset(readData('mocap/cmu_131_01_start_walk_stop.bvh'), 'cmu_131_01_start_walk_stop.bvh').asset;
    const toes = toeFigures(input);
    expect(toes.length).toBe(2);
    for (const t of toes) {
      expect(t.error).toBeLessThan(0.005);
      expect(t.tipTurn).toBeLessThan(1e-3);
    }
    input.dispose();
  });
});
