// The second real walk of issue 4's quality figures: CMU 131_01, a stylised start-walk-stop in
// the 3ds Max release (LeftHip/LeftKnee/LeftAnkle/LeftToe, 994 frames, no T-pose frame, hips low),
// over the same generated grounds as CMU 02_01 (terrain_adapt.test.mjs), used where it stands.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { hasData, readData } from './data.mjs';
import { adaptOverGrounds, grounds } from './terrain_grounds.mjs';

const file = 'mocap/cmu_131_01_start_walk_stop.bvh';
let runs = {};
let input;

// Per frame, the height over the ground minus the clearance of every point that has no
// offset from its joint (ball and toe joints), with its contact flag: { name, leg, role, err: [], down: [] }.
function jointPointErrors({ asset, report, ground }) {
  const names = asset.info.jointNames;
  const pos = asset.modelPositions(0);
  const J = names.length, n = asset.info.clips[0].frames;
  const out = [];
  for (const p of report.points) {
    if (p.derived || Math.hypot(...p.offset) > 1e-6) continue;
    const j = names.indexOf(p.joint);
    const pts = new Float32Array(3 * n);
    for (let f = 0; f < n; f++) for (let a = 0; a < 3; a++) pts[3 * f + a] = pos[3 * (f * J + j) + a];
    const hit = ground.project(pts);
    const down = new Uint8Array(n);
    for (const [a, b] of p.ranges) down.fill(1, a, b + 1);
    const err = Array.from({ length: n }, (_, f) => (hit.hit[f] ? pts[3 * f + 1] - hit.points[3 * f + 1] - p.clearance : NaN));
    out.push({ name: p.name, leg: p.leg, role: p.role, err, down });
  }
  return out;
}

describe.skipIf(!hasData)('adapt: CMU 131_01 start-walk-stop over generated ground', () => {
  beforeAll(async () => {
    const core = await loadCore();
    input = core.loadAsset(readData(file), file).asset;
    runs = adaptOverGrounds(core, input);
  });

  it('maps both feet from the 3ds Max names, derives the heels, keeps frames and joint names', () => {
    const { asset, report } = runs.flat;
    expect(report.firstFrame).toBe(0); // no T-pose frame in this release
    expect(report.legs.map((l) => l.ankle).sort()).toEqual(['LeftAnkle', 'RightAnkle']);
    expect(report.points.filter((p) => p.derived && p.role === 'heel')).toHaveLength(2);
    expect(asset.info.jointNames).toEqual(input.info.jointNames);
    expect(asset.info.clips[0].frames).toBe(994);
  });

  it.each(Object.keys(grounds))('%s: no step in the root height, bones within the stretch limits, knees forward', (name) => {
    const { metrics, params } = runs[name].report;
    expect(metrics.rootAccelOutput).toBeLessThanOrEqual(metrics.rootAccelInput + 0.01);
    expect(metrics.boneScaleMin).toBeGreaterThanOrEqual(params.stretchMin - 1e-4);
    expect(metrics.boneScaleMax).toBeLessThanOrEqual(params.stretchMax + 1e-4);
    expect(metrics.minKneeAgreement).toBeGreaterThan(0);
  });

  it.each(Object.keys(grounds))('%s: no foot joint sinks more than 1 cm beyond its own dip', (name) => {
    // stairs down: 15.9 cm before (the left heel at frame 775, the toe tip pulled back into the fit
    // by a heel touching down again tilted the foot into the step)
    expect(runs[name].report.metrics.maxSink).toBeLessThan(0.01);
  });

  it.each(Object.keys(grounds))('%s: rolling on the ball (heel up, ball and toe tip down) the ball stays on its clearance', (name) => {
    // The right foot turns on its ball for 30 frames (404-435) while the input bends the toe tip
    // 2.6 cm below its clearance: the tip, fitted into the foot plane with the ball, tilted the
    // whole foot heel down, and the clearance lift then raised the locked ball 6.5 cm. The foot
    // now keeps its pitch and the toe bend rests the tip.
    const { report } = runs[name];
    let worst = 0, frames = 0;
    for (const ball of jointPointErrors(runs[name]).filter((p) => p.role === 'ball')) {
      const downOf = (role) => {
        const down = new Uint8Array(ball.down.length);
        for (const [a, b] of report.points.find((p) => p.leg === ball.leg && p.role === role).ranges) down.fill(1, a, b + 1);
        return down;
      };
      const heel = downOf('heel'), tip = downOf('toe');
      for (let f = 0; f < ball.down.length; f++)
        if (ball.down[f] && tip[f] && !heel[f] && Number.isFinite(ball.err[f])) (worst = Math.max(worst, Math.abs(ball.err[f]))), frames++;
    }
    expect(frames).toBeGreaterThan(100);
    expect(worst).toBeLessThan(0.01);
  });

  it('flat: contact error and drift no worse than now (0.21 cm, 0.44 cm; 0.33 cm, 0.97 cm before the roll and toe-reach fixes, 2.24 cm, 1.14 cm before the toe fixes, 6.5 cm, 2.6 cm before the ball-roll fixes)', () => {
    const m = runs.flat.report.metrics;
    expect(m.maxContactError).toBeLessThan(0.003);
    expect(m.maxDrift).toBeLessThan(0.005);
  });

  it.each(Object.keys(grounds))('%s: every ankle on its target within the IK tolerance, as the report counts it', (name) => {
    // FABRIK's 32 iterations alone leave 54-149 frames short here; the two-bone finish places them.
    const { asset, report } = runs[name];
    const names = asset.info.jointNames, J = names.length, pos = asset.modelPositions(0);
    let worst = 0;
    report.legs.forEach((leg, l) => {
      const j = names.indexOf(leg.ankle), t = report.ankleTargets[l];
      for (let f = 0; f < asset.info.clips[0].frames; f++)
        worst = Math.max(worst, Math.hypot(pos[3 * (f * J + j)] - t[3 * f], pos[3 * (f * J + j) + 1] - t[3 * f + 1], pos[3 * (f * J + j) + 2] - t[3 * f + 2]));
    });
    expect(worst).toBeLessThan(report.params.ikTolerance + 1e-4);
    expect(report.metrics.ikUnconvergedFrames).toBe(0);
  });

  it.each(Object.keys(grounds))('%s: a toe tip slow in the input stays on its spot, down or not, while the foot is planted', (name) => {
    // The issue counts every stretch of more than 5 frames under 0.15 m/s as a contact. The input
    // moves the toes on the planted foot (the tips slide 1-3 cm): the tips slid 5-11.4 mm (the
    // right tip over frames 79-125, the foot on its heel) before the toe bend held them.
    const { asset, report } = runs[name];
    const names = asset.info.jointNames, J = names.length, n = asset.info.clips[0].frames, fps = asset.info.clips[0].fps;
    const pin = input.modelPositions(0), pout = asset.modelPositions(0);
    let worst = 0, stretches = 0;
    for (const tip of report.points.filter((p) => p.role === 'toe')) {
      const j = names.indexOf(tip.joint), xz = (pos, f) => [pos[3 * (f * J + j)], pos[3 * (f * J + j) + 2]];
      const speed = (f) => {
        const a = Math.max(0, f - 1), b = Math.min(n - 1, f + 1), [x0, z0] = xz(pin, a), [x1, z1] = xz(pin, b);
        return (Math.hypot(x1 - x0, z1 - z0) * fps) / (b - a);
      };
      for (let f = 0; f < n; ) {
        let e = f;
        while (e < n && speed(e) < 0.15) e++;
        const planted = e - f > 5 && report.pivots[tip.leg].slice(f, e).every((p) => p >= 0);
        if (planted) {
          stretches++;
          const [x0, z0] = xz(pout, f);
          for (let g = f; g < e; g++) worst = Math.max(worst, Math.hypot(xz(pout, g)[0] - x0, xz(pout, g)[1] - z0));
        }
        f = Math.max(e, f + 1);
      }
    }
    expect(stretches).toBeGreaterThan(10);
    expect(worst).toBeLessThan(0.004); // 0.8-2.6 mm (6.3-6.6 before the roll and toe-reach fixes)
  });

  it('turning on the ball as the toe tip lifts, the foot does not swing round at once', () => {
    // Right foot, frames 436-446: the foot turns on ball and tip, then on the ball alone. The turn
    // the two locks held snapped back to the input heading on the tip's last frame: the ankle
    // target moved 2.8 cm in one frame (the heel 3.6 cm); the held turn now fades over the blend.
    const t = runs.flat.report.ankleTargets[1];
    let most = 0;
    for (let f = 437; f <= 446; f++) most = Math.max(most, Math.hypot(t[3 * f] - t[3 * f - 3], t[3 * f + 2] - t[3 * f - 1]));
    expect(most).toBeLessThan(0.01);
  });

  it('stairs down: turning on the spot at a step edge, the foot rises onto its locked toe instead of lifting it', () => {
    // Left foot, frames 769-778: the clip turns on the toe tip while the heel swings back over the
    // higher tread; the clearance lift raised the whole foot to clear the heel, the locked tip
    // 13.5 cm over its clearance. Now the foot turns about the tip (the tip's contact error is
    // the clip's flat-ground worst again).
    const m = runs['stairs down'].report.metrics;
    expect(m.maxContactError).toBeLessThan(runs.flat.report.metrics.maxContactError + 0.005);
    expect(m.maxSink).toBeLessThan(0.01);
  });

  // The contact and drift targets (measured at this commit, mm).
  it.each(Object.keys(grounds))('%s: in contact every foot joint within 1 cm of its clearance', (name) => {
    // 2.1 mm (3.3-3.8 before a straight leg's ankle took its target rotation). Before: 22.4-33.3 mm (the toe tips the capture curls 3-6 cm into the floor, held
    // under by a bend limited to 30° of the input's; tips that never come down as one-frame
    // contacts), then 12.5-13.1 (the right ball as its foot turned up about it for the curled tip,
    // the heel into the ground and the lift raising the ball)
    expect(runs[name].report.metrics.maxContactError).toBeLessThan(0.01);
  });

  it.each(Object.keys(grounds))('%s: a foot joint drifts less than 5 mm over every slow stretch', (name) => {
    // 2.9 mm on every ground; 4.4 before 1-2-frame contacts were dropped (the right heel down
    // for frames 436-437 as the foot turned on its ball). Before:
    // 9.0-9.7 (the left heel at lift-off, frame 632, as the input rolled the planted foot and
    // turned its toe sideways; the same heel touching down right after the turn on the spot,
    // 491-501), 10.7-13.5 before the toe tips gave way to heel and ball.
    expect(runs[name].report.metrics.maxDrift).toBeLessThan(0.005);
  });

  it('stairs up: a foot moved off a step edge is released over more of its swing', () => {
    // Right foot, frames 700-720: its contact was moved 20 cm along its length off a step edge.
    // Released over the 8 blend frames, the ankle outran the input's by 35 mm per frame; the
    // blend now takes as many frames as keep it to about twice the input ankle's speed.
    const { asset, report } = runs['stairs up'];
    const names = asset.info.jointNames, J = names.length;
    const j = names.indexOf('RightAnkle'), pin = input.modelPositions(0), pout = asset.modelPositions(0);
    const step = (p, f) => Math.hypot(p[3 * (f * J + j)] - p[3 * ((f - 1) * J + j)], p[3 * (f * J + j) + 2] - p[3 * ((f - 1) * J + j) + 2]);
    let most = 0;
    for (let f = 700; f <= 720; f++) most = Math.max(most, step(pout, f) - step(pin, f));
    expect(report.legs.map((l) => l.ankle)).toContain('RightAnkle');
    expect(most).toBeLessThan(0.03); // 24 mm
  });

  it('after the turn on the spot the foot shuffles without a pop', () => {
    // Left foot, frames 381-489: the input ball slides 9.5 cm while down, and the foot lifts for
    // two frames only (the ankle travels 1 cm) before the heel comes down. The lock's displacement
    // was released in those two frames, 46-50 mm per frame over the input's step; it is now
    // carried into the next contact and released in the next swing.
    const { asset, report } = runs.flat;
    const names = asset.info.jointNames, J = names.length;
    const j = names.indexOf(report.legs[0].ankle), pin = input.modelPositions(0), pout = asset.modelPositions(0);
    const step = (p, f) => Math.hypot(p[3 * (f * J + j)] - p[3 * ((f - 1) * J + j)], p[3 * (f * J + j) + 2] - p[3 * ((f - 1) * J + j) + 2]);
    let most = 0;
    for (let f = 486; f <= 500; f++) most = Math.max(most, step(pout, f) - step(pin, f));
    expect(report.legs[0].ankle).toBe('LeftAnkle');
    expect(most).toBeLessThan(0.01);
  });
});
