// Stages 2-7 of the terrain adaptation, each on its own: capture floor and T-pose, foot mapping,
// contacts, the root spring, the hip spheres; numbers on the real CMU walks where present.
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { paramGroups } from '../../wasm/js/params.mjs';
import {
  analyse, coreTerrainDefaults, groundFromPreset, hipOffsets, placePreset, rootOffsets, springFilter, terrainDefaults, terrainParams,
} from '../../wasm/js/terrain.mjs';
import { hasData, readData } from './data.mjs';

const walk = 'mocap/cmu_02_01_walk.bvh';
const enc = (s) => new TextEncoder().encode(s);

async function load(rel) {
  const core = await loadCore();
  const r = core.loadAsset(readData(rel), rel);
  if (!r.ok) throw new Error(r.error);
  return { core, asset: r.asset };
}

// A still biped with Mixamo names: maps feet from names without any motion to speak of.
function mixamoBvh() {
  const leg = (side, x) => `  JOINT mixamorig:${side}UpLeg\n  {\n   OFFSET ${x} -0.05 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n` +
    `   JOINT mixamorig:${side}Leg\n   {\n    OFFSET 0 -0.42 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n` +
    `    JOINT mixamorig:${side}Foot\n    {\n     OFFSET 0 -0.42 0\n     CHANNELS 3 Zrotation Xrotation Yrotation\n` +
    `     JOINT mixamorig:${side}ToeBase\n     {\n      OFFSET 0 -0.06 0.12\n      CHANNELS 3 Zrotation Xrotation Yrotation\n` +
    `      JOINT mixamorig:${side}Toe_End\n      {\n       OFFSET 0 0 0.06\n       CHANNELS 3 Zrotation Xrotation Yrotation\n` +
    `       End Site\n       {\n        OFFSET 0 0 0.01\n       }\n      }\n     }\n    }\n   }\n  }\n`;
  const joints = 1 + 2 * 5 + 0;
  const frame = (f) => `0 0.97 ${(f * 0.0).toFixed(3)} ` + Array(3 + 3 * (joints - 1)).fill(0).join(' ');
  return `HIERARCHY\nROOT mixamorig:Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n` +
    leg('Left', 0.1) + leg('Right', -0.1) + `}\nMOTION\nFrames: 10\nFrame Time: 0.033333\n` +
    Array.from({ length: 10 }, (_, f) => frame(f)).join('\n') + '\n';
}

describe('terrain parameters', () => {
  it('the C++ table the core was built with is the registry\'s, field by field', async () => {
    const core = await loadCore();
    const cpp = core.module.terrainParamTable();
    const registry = paramGroups().find((g) => g.group === 'terrain').params;
    expect(cpp.map((e) => e.name)).toEqual(registry.map((d) => d.name));
    const close = (a, b) => Math.abs(a - b) <= 1e-6 * Math.max(1, Math.abs(b)); // C++ holds floats
    for (const [i, d] of registry.entries()) {
      const e = cpp[i];
      const kind = d.type === 'number' ? (d.integer ? 'integer' : 'number') : d.type === 'string' ? 'option' : 'boolean';
      const field = d.field.replace(/\.([xyz])$/, (_, c) => `[${'xyz'.indexOf(c)}]`);
      expect([d.name, e.kind, e.field, e.unit]).toEqual([d.name, kind, field, d.type === 'number' ? d.unit.replace('×', 'x') : '']);
      if (d.type === 'number') {
        expect([d.name, close(e.default, d.default), close(e.min, d.min), close(e.max, d.max)]).toEqual([d.name, true, true, true]);
        if (d.integer) expect([d.name, [d.default, d.min, d.max, d.step].every(Number.isInteger)]).toEqual([d.name, true]);
      } else expect([d.name, e.default]).toEqual([d.name, d.default]);
      if (d.type === 'string') expect([d.name, e.options]).toEqual([d.name, d.options]);
    }
    // terrainDefaults (the adapt report's params) is the same table
    const defaults = coreTerrainDefaults(core);
    expect(Object.keys(defaults)).toEqual(cpp.map((e) => e.name));
    for (const e of cpp) expect([e.name, defaults[e.name]]).toEqual([e.name, e.default]);
  });
  it('the core refuses each number outside the table\'s range, naming it (the JS side clamps first)', async () => {
    const core = await loadCore();
    const walk = core.sample('walk').asset;
    const ground = groundFromPreset(core, { kind: 'flat' }).ground;
    const adaptWith = (params) => {
      const out = new core.module.AssetHandle();
      const r = core.module.terrainAdapt(out, walk.handle, 0, ground.handle, params, [], []);
      out.delete();
      return r;
    };
    for (const d of paramGroups().find((g) => g.group === 'terrain').params.filter((q) => q.type === 'number')) {
      const span = Math.max(1, d.max - d.min);
      for (const v of [d.min - span, d.max + span, ...(d.integer ? [] : [NaN])]) { // an integer is rounded first
        const r = adaptWith({ ...terrainDefaults(), [d.name]: v });
        expect([d.name, v, r.ok, r.error]).toEqual([d.name, v, false, `adapt: parameter ${d.name} is out of range`]);
      }
    }
    expect(adaptWith({ ...terrainDefaults(), rayDirectionY: 0 })).toEqual({ ok: false, error: 'adapt: parameter rayDirection is out of range' });
    ground.dispose();
    walk.dispose();
  });
  it('out-of-range values are clamped and said so', () => {
    const { params, problems } = terrainParams({ speedThreshold: 99 });
    expect(params.speedThreshold).toBe(10);
    expect(problems[0]).toMatch(/terrain.speedThreshold: 99 is outside/);
  });
});

describe('stage 3 spring: critically damped, exact integration', () => {
  it('keeps constants, smooths a step without overshoot and without lag', async () => {
    const core = await loadCore();
    expect([...springFilter(core, Array(50).fill(0.3), 0.2, 30)].every((v) => Math.abs(v - 0.3) < 1e-6)).toBe(true);
    const step = Array.from({ length: 241 }, (_, i) => (i < 120 ? 0 : 0.17));
    const out = springFilter(core, step, 0.15, 120);
    expect(Math.min(...out)).toBeGreaterThanOrEqual(-1e-6);
    expect(Math.max(...out)).toBeLessThanOrEqual(0.17 + 1e-6);
    for (let i = 1; i < out.length; i++) expect(out[i]).toBeGreaterThanOrEqual(out[i - 1] - 1e-6); // monotone
    expect(out[120] + out[119]).toBeCloseTo(0.17, 2); // forward-backward: centred on the step
    let jerk = 0;
    for (let i = 1; i + 1 < out.length; i++) jerk = Math.max(jerk, Math.abs(out[i + 1] - 2 * out[i] + out[i - 1]));
    expect(jerk).toBeLessThan(0.001); // the raw step has 0.17 m/frame²
  });
  it('does not depend on the frame rate beyond sampling (exact, not Euler)', async () => {
    const core = await loadCore();
    const at = (fps) => springFilter(core, Array.from({ length: 2 * fps + 1 }, (_, i) => (i < fps ? 0 : 1)), 0.2, fps);
    const a = at(30), b = at(120);
    // The same curve at 30 and 120 fps, to within what sampling the forward result changes in
    // the backward pass (a per-frame Euler step would differ by tens of percent at 30 fps).
    for (const t of [0.8, 1.0, 1.25, 1.5]) expect(Math.abs(a[Math.round(t * 30)] - b[Math.round(t * 120)])).toBeLessThan(0.03);
  });
});

describe('stage 6 hip target: the least move into the leg spheres', () => {
  it('moves the hips only when a target is out of reach, by the shortfall', async () => {
    const core = await loadCore();
    const n = 3;
    // Leg 0 reaches 0.9 m; its target is 1.0 m below the socket on frame 1, in reach elsewhere.
    const sockets = new Float32Array(2 * n * 3);
    const targets = new Float32Array(2 * n * 3);
    for (let f = 0; f < n; f++) {
      targets.set([0, f === 1 ? -1.0 : -0.8, 0], 3 * f);
      sockets.set([0.2, 0, 0], 3 * (n + f));
      targets.set([0.2, -0.8, 0], 3 * (n + f));
    }
    const r = hipOffsets(core, sockets, targets, [0.9, 0.9], 0, 30);
    expect(r.ok).toBe(true);
    expect(r.offsets[4]).toBeCloseTo(-0.1, 4);
    expect(Math.abs(r.offsets[1])).toBeLessThan(1e-6);
    expect(Math.abs(r.offsets[7])).toBeLessThan(1e-6);
  });
});

describe('stage 2 capture floor and T-pose, stage 4 contacts (CMU)', () => {
  it.skipIf(!hasData)('02_01 walk: T-pose frame 0 found, the floor rises 1-2 % along the walk, three joints per foot', async () => {
    const { core, asset } = await load(walk);
    const an = analyse(core, asset);
    expect(an.ok).toBe(true);
    expect(an.firstFrame).toBe(1);
    const rise = Math.hypot(an.floor.slopeX, an.floor.slopeZ);
    expect(rise).toBeGreaterThan(0.01);
    expect(rise).toBeLessThan(0.02);
    expect(an.hip).toBe('Hips');
    expect(an.legs.map((l) => l.ankle)).toEqual(['LeftFoot', 'RightFoot']);
    expect(an.legs.map((l) => l.upper)).toEqual(['LeftUpLeg', 'RightUpLeg']);
    expect(an.points.map((p) => p.name)).toEqual([
      'LeftFoot heel (derived)', 'LeftToeBase', 'LeftToeBase_end', 'RightFoot heel (derived)', 'RightToeBase', 'RightToeBase_end',
    ]);
    expect(an.notes.some((n) => /no heel joint/.test(n))).toBe(true);
    // The floor is the file's own y = 0, tilted: CMU joint centres sit inside the foot, so the
    // lowest contact is 3-6 cm over it, and the report warns of it (more than 3 cm).
    expect(an.floor.level).toBe('file');
    expect(an.floor.offset).toBe(0);
    expect(an.floor.lowestContact).toBeGreaterThan(0.03);
    expect(an.floor.lowestContact).toBeLessThan(0.06);
    expect(Math.min(...an.points.map((p) => p.clearance))).toBeCloseTo(an.floor.lowestContact, 6);
    expect(an.notes.some((n) => /^warning: the feet's lowest contacts sit 4\.\d cm off the file's floor/.test(n))).toBe(true);
    for (const p of an.points) expect(p.clearance).toBeLessThan(0.1);
    // floorLevel contacts: the lowest point's contacts are the floor; a height: that level.
    const byContacts = analyse(core, asset, { params: { floorLevel: 'contacts' } });
    expect(byContacts.floor.offset).toBeCloseTo(an.floor.lowestContact, 6);
    expect(Math.min(...byContacts.points.map((p) => p.clearance))).toBe(0);
    const byHeight = analyse(core, asset, { params: { floorLevel: 'height', floorHeight: 0.02 } });
    expect(byHeight.floor.offset).toBeCloseTo(0.02, 6);
    for (const [i, p] of byHeight.points.entries()) expect(p.clearance).toBeCloseTo(an.points[i].clearance - 0.02, 5);
    expect(byHeight.notes.some((n) => /level from the given height at 0\.020 m/.test(n))).toBe(true);
    // 343 analysed frames at 120 fps of a walk: 2-4 stance phases per foot joint, none on frame 0,
    // and every foot is down for 45-75 % of the time.
    for (const p of an.points) {
      expect(p.ranges.length).toBeGreaterThanOrEqual(2);
      expect(p.ranges.length).toBeLessThanOrEqual(4);
      expect(p.ranges[0][0]).toBeGreaterThanOrEqual(1);
      const down = p.ranges.reduce((s, [a, b]) => s + b - a + 1, 0) / 343;
      expect(down).toBeGreaterThan(0.3);
      expect(down).toBeLessThan(0.75);
    }
    asset.dispose();
  });

  it.skipIf(!hasData)('other releases: 3ds Max names without a T-pose, DAZ names without toes', async () => {
    let { core, asset } = await load('mocap/cmu_131_01_start_walk_stop.bvh');
    let an = analyse(core, asset);
    expect(an.ok).toBe(true);
    expect(an.firstFrame).toBe(0);
    expect(an.legs.map((l) => l.ankle)).toEqual(['LeftAnkle', 'RightAnkle']);
    expect(an.points.filter((p) => p.leg === 0).map((p) => p.role)).toEqual(['heel', 'ball', 'toe']);
    asset.dispose();
    ({ core, asset } = await load('mocap/cmu_49_04_run_leap.bvh'));
    expect(analyse(core, asset).firstFrame).toBe(1);
    asset.dispose();
    ({ core, asset } = await load('mocap/cmu_02_03_run_jog_daz.bvh'));
    an = analyse(core, asset);
    expect(an.ok).toBe(true);
    expect(an.legs.map((l) => l.ankle).sort()).toEqual(['lFoot', 'rFoot']);
    expect(an.points.filter((p) => p.leg === 0).map((p) => p.role)).toEqual(['heel', 'toe']);
    asset.dispose();
  });

  it.skipIf(!hasData)('131_01: every contact comes down onto its clearance (a run that stays over the settle height is not down)', async () => {
    // The stylised walk slows its toe tips 2-4 cm over their clearance (frame 989: 3.7 cm); such a
    // run used to be kept as a one-frame contact at its lowest frame, so the foot was pulled there.
    const { core, asset } = await load('mocap/cmu_131_01_start_walk_stop.bvh');
    const an = analyse(core, asset);
    const names = asset.info.jointNames, J = names.length, pos = asset.modelPositions(0);
    const settle = 0.2 * terrainDefaults().heightThreshold;
    let runs = 0;
    for (const p of an.points) {
      if (p.derived || Math.hypot(...p.offset) > 1e-6) continue;
      const j = names.indexOf(p.joint);
      const height = (f) => {
        const [x, y, z] = pos.slice(3 * (f * J + j), 3 * (f * J + j) + 3);
        return y - (an.floor.slopeX * (x - an.floor.pivotX) + an.floor.slopeZ * (z - an.floor.pivotZ) + an.floor.offset) - p.clearance;
      };
      for (const [a, b] of p.ranges) {
        let lowest = Infinity;
        for (let f = a; f <= b; f++) lowest = Math.min(lowest, height(f));
        expect(lowest, `${p.name} ${a}-${b}`).toBeLessThanOrEqual(settle + 1e-4);
        runs++;
      }
    }
    expect(runs).toBeGreaterThan(30);
    asset.dispose();
  });

  it.skipIf(!hasData)('131_01 (120 fps): no contact of 1-2 frames is left after the settle trim; the Fox (24 fps) keeps its short ones', async () => {
    // The right heel came down for frames 436-437 as the foot turned on its ball (trimmed from a
    // longer run that hovered over the settle height): its lock jumped the foot 4.5 mm.
    const { core, asset } = await load('mocap/cmu_131_01_start_walk_stop.bvh');
    const an = analyse(core, asset);
    const shortest = Math.min(...an.points.flatMap((p) => p.ranges.map(([a, b]) => b - a + 1)));
    expect(shortest).toBeGreaterThanOrEqual(3);
    asset.dispose();
    // The Fox's own test (terrain_adapt.test.mjs) asserts a contact on every paw point.
  });

  it.skipIf(!hasData)('detached foot controllers (Quaternius Foot.L beside UpperLeg.L > LowerLeg.L) map to their leg', async () => {
    const { core, asset } = await load('gltf/Quaternius_robot.glb');
    const clip = asset.info.clips.findIndex((c) => c.name === 'Robot_Walking');
    const an = analyse(core, asset, { clip, params: { speedThreshold: 10 } });
    expect(an.ok).toBe(true);
    expect(an.hip).toBe('Body');
    expect(an.legs.map((l) => [l.upper, l.knee, l.ankle])).toEqual([
      ['UpperLeg.L', 'LowerLeg.L', 'Foot.L'], ['UpperLeg.R', 'LowerLeg.R', 'Foot.R'],
    ]);
    expect(an.notes.filter((n) => /is a controller of its own/.test(n)).length).toBe(2);
    // Each foot is down for about half of its 24-frame cycle.
    for (const p of an.points) expect(p.ranges.reduce((s, [a, b]) => s + b - a + 1, 0)).toBeGreaterThan(5);
    asset.dispose();
  });

  it.skipIf(!hasData)('a figure far from metre size is analysed in metres (Fox: 0.01 m per unit), reported in its units', async () => {
    const { core, asset } = await load('gltf/Fox.glb');
    const clip = asset.info.clips.findIndex((c) => c.name === 'Walk');
    const an = analyse(core, asset, { clip });
    expect(an.ok).toBe(true);
    expect(an.legs.length).toBe(4);
    expect(an.notes.some((n) => /analysed in metres at 0\.01/.test(n))).toBe(true);
    // The paws' contacts lie about 1 unit (1 cm) over the file's floor: reported in file units.
    expect(an.floor.offset).toBe(0);
    expect(Math.abs(an.floor.lowestContact)).toBeGreaterThan(0.1);
    expect(Math.abs(an.floor.lowestContact)).toBeLessThan(5);
    // Clearances in file units too: every paw within 10 units (10 cm) of the floor in contact.
    for (const p of an.points) expect(p.clearance).toBeLessThan(10);
    asset.dispose();
  });

  it('Mixamo names map to ankle, ball and toe', async () => {
    const core = await loadCore();
    const r = core.loadAsset(enc(mixamoBvh()), 'mixamo.bvh', { unitScale: 1 });
    expect(r.ok).toBe(true);
    const an = analyse(core, r.asset);
    expect(an.ok).toBe(true);
    expect(an.legs.map((l) => l.ankle)).toEqual(['mixamorig:LeftFoot', 'mixamorig:RightFoot']);
    expect(an.points.filter((p) => p.leg === 0).map((p) => p.name)).toEqual([
      'mixamorig:LeftFoot heel (derived)', 'mixamorig:LeftToeBase', 'mixamorig:LeftToe_End',
    ]);
    // Standing still: every foot point is down on every frame.
    for (const p of an.points) expect(p.ranges).toEqual([[0, 9]]);
    r.asset.dispose();
  });

  it.skipIf(!hasData)('manual tags win over detection, both ways', async () => {
    const { core, asset } = await load(walk);
    const auto = analyse(core, asset);
    const [a, b] = auto.points[1].ranges[0];
    const tagged = analyse(core, asset, {
      tags: [{ point: 1, first: a, last: b, down: false }, { point: 2, first: 200, last: 210, down: true }],
    });
    expect(tagged.points[1].ranges[0][0]).toBeGreaterThan(b);
    const covered = tagged.points[2].ranges.some(([x, y]) => x <= 200 && y >= 210);
    expect(covered).toBe(true);
    asset.dispose();
  });

  it.skipIf(!hasData)('speed and height thresholds move the contacts as they should', async () => {
    const { core, asset } = await load(walk);
    const frames = (an, k) => an.points[k].ranges.reduce((s, [a, b]) => s + b - a + 1, 0);
    const loose = analyse(core, asset, { params: { speedThreshold: 1.0 } });
    const tight = analyse(core, asset, { params: { speedThreshold: 0.2 } });
    const low = analyse(core, asset, { params: { heightThreshold: 0.01 } });
    for (let k = 0; k < 6; k++) {
      expect(frames(loose, k)).toBeGreaterThanOrEqual(frames(tight, k));
      expect(frames(analyse(core, asset), k)).toBeGreaterThanOrEqual(frames(low, k));
    }
    asset.dispose();
  });

  it('a clip without recognisable feet is a clear error', async () => {
    const core = await loadCore();
    const bvh = 'HIERARCHY\nROOT Body\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n JOINT Arm\n {\n  OFFSET 0 1 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\nMOTION\nFrames: 3\nFrame Time: 0.033333\n0 0 0 0 0 0\n0 0 0 0 0 0\n0 0 0 0 0 0\n';
    const r = core.loadAsset(enc(bvh), 'blob.bvh', { unitScale: 1 });
    expect(r.ok).toBe(true);
    expect(analyse(core, r.asset).error).toMatch(/feet: found 0 foot/);
    r.asset.dispose();
  });
});

describe('stage 3 root projection over generated ground (CMU walk)', () => {
  it.skipIf(!hasData)('stairs: the root climbs smoothly by the rise under it; flat: it keeps the capture floor', async () => {
    const { core, asset } = await load(walk);
    const placed = placePreset(core, asset, { kind: 'stairs', riser: 0.17, tread: 0.3, count: 10 }, { ahead: 1 });
    expect(placed.ok).toBe(true);
    const { ground } = groundFromPreset(core, placed.preset);
    const r = rootOffsets(core, asset, ground);
    expect(r.ok).toBe(true);
    const o = r.offsets;
    const n = o.length;
    for (let i = 1; i < n; i++) expect(o[i]).toBeGreaterThanOrEqual(o[i - 1] - 1e-4); // never steps back down
    let accel = 0;
    for (let i = 2; i + 1 < n; i++) accel = Math.max(accel, Math.abs(o[i + 1] - 2 * o[i] + o[i - 1]));
    expect(accel).toBeLessThan(0.002); // m/frame²: a 0.17 m step spread over many frames
    // Under the hips at the end: how many treads the hip has passed since the origin, in risers,
    // less the capture floor's own rise there.
    expect(o[n - 1]).toBeGreaterThan(0.17 * 6);
    expect(o[n - 1]).toBeLessThan(0.17 * 10);
    ground.dispose();
    const flat = groundFromPreset(core, { kind: 'flat', origin: [0, 0, 0] }).ground;
    const f = rootOffsets(core, asset, flat).offsets;
    const an = analyse(core, asset);
    // Flat y = 0 ground vs the tilted capture floor: the offset is minus the floor height under the hips.
    const hip = rootOffsets(core, asset, flat).hip;
    for (const i of [20, 150, 300]) {
      const floorY = an.floor.slopeX * (hip[3 * i] - an.floor.pivotX) + an.floor.slopeZ * (hip[3 * i + 2] - an.floor.pivotZ) + an.floor.offset;
      expect(f[i]).toBeCloseTo(-floorY, 2);
    }
    flat.dispose();
    asset.dispose();
  });
});
