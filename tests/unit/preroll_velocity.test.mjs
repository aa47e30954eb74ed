// Pre-roll meeting the shot with the shot's velocity (issue 5): given the shot's frame after the
// target, the last pre-roll step equals the shot's first step per vertex, the keys stay exact and
// the motion stays continuous; without it the pre-roll stops (smooth ease) or keeps its own speed.
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { param } from '../../wasm/js/params.mjs';
import * as command from '../../wasm/js/commands/preroll.mjs';
import { skinAssetMesh } from '../../wasm/js/autorig.mjs';
import { quietContext, writeTubeObjs } from './run_fixtures.mjs';
import { createPreroll, makeTube } from '../../wasm/js/preroll.mjs';
import { bboxDiagonal, maxDistance } from './geometry.mjs';

const core = await loadCore();
const N = 30;
const straight = makeTube(core, {});
const target = makeTube(core, { bend: 90 }).target;
const next = makeTube(core, { bend: 94, twist: 3 }).target; // the shot keeps bending, and twists

// Per vertex: the step of frame f-1 -> f of a flat (N+1)*#V*3 sequence.
function step(positions, f, count) {
  return positions.subarray(f * count, (f + 1) * count).map((x, i) => x - positions[(f - 1) * count + i]);
}
// Largest per-vertex distance between two steps, relative to the largest shot step.
function mismatch(a, b) {
  let worst = 0;
  let scale = 0;
  for (let i = 0; i < a.length; i += 3) {
    worst = Math.max(worst, Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]));
    scale = Math.max(scale, Math.hypot(b[i], b[i + 1], b[i + 2]));
  }
  return worst / scale;
}

function run(ease, shot, extra = {}) {
  const r = createPreroll(core, {
    neutral: straight.positions, triangles: straight.triangles, target, frames: N, ease, align: 'none',
    ...(shot && { shotNext: next, shotNextTriangles: straight.triangles }), ...extra,
  });
  if (!r.ok) throw new Error(r.error);
  const seq = r.preroll.sequence('poisson', { crossings: false });
  const info = r.preroll.info;
  r.preroll.dispose();
  return { seq, info };
}

describe.each(['smooth', 'linear'])('velocity match on the bending tube, %s ease', (ease) => {
  const shotStep = next.map((x, i) => x - target[i]);
  const count = target.length;
  const without = run(ease, false);
  const withShot = run(ease, true);

  it('the last step takes the shot velocity (a large mismatch without it)', () => {
    const before = mismatch(step(without.seq.positions, N, count), shotStep);
    const after = mismatch(step(withShot.seq.positions, N, count), shotStep);
    console.log(`${ease}: last-step velocity mismatch ${(before * 100).toFixed(1)}% -> ${(after * 100).toFixed(2)}%`);
    expect(withShot.info.matchFrames).toBe(param('preroll.matchFrames').default); // the core's default is the registry's
    expect(before).toBeGreaterThan(0.25);
    expect(after).toBeLessThan(0.03);
  });

  it('keeps the endpoints exact and the motion continuous', () => {
    const diag = bboxDiagonal(target);
    const last = withShot.seq.positions.subarray(N * count);
    expect(maxDistance(last, target)).toBeLessThan(1e-5 * diag);
    expect(maxDistance(withShot.seq.positions.subarray(0, count), straight.positions)).toBeLessThan(1e-5 * diag);
    expect(withShot.seq.stepRatio).toBeLessThanOrEqual(3);
    // Before the window the frames are untouched.
    const f = N - 8;
    expect(maxDistance(withShot.seq.positions.subarray(f * count, (f + 1) * count), without.seq.positions.subarray(f * count, (f + 1) * count))).toBeLessThan(1e-6 * diag);
  });
});

describe('velocity match errors and limits', () => {
  it('shrinks the window to the frames after the last intermediate key, and refuses fewer than 2', () => {
    const mid = makeTube(core, { bend: 80 }).target;
    const shrunk = run('linear', true, { via: [{ name: 'late', positions: mid, frame: N - 4 }] });
    expect(shrunk.info.matchFrames).toBe(4);
    const r = createPreroll(core, {
      neutral: straight.positions, triangles: straight.triangles, target, frames: N, align: 'none',
      via: [{ name: 'late', positions: mid, frame: N - 1 }], shotNext: next,
    });
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(/at least 2 frames between frame 29/);
  });
  it('refuses a shot frame of another topology, naming it', () => {
    const r = createPreroll(core, {
      neutral: straight.positions, triangles: straight.triangles, target, frames: N, shotNext: next.subarray(0, 30),
    });
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(/shot's next frame has 10 vertices/);
  });
});

describe('rigless preroll --shot', () => {
  it('meets a shot at half the pre-roll fps (step twice the shot frame), reports it, and replays to the same bytes', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'rigless-velocity-'));
    const tube = writeTubeObjs(core, dir, { bend: 60 });
    const shot = writeTubeObjs(core, dir, { bend: 64, prefix: 'shot' }).target;
    const report = join(dir, 'report.json');
    const out = join(dir, 'seq', 'p.%02d.obj');
    const args = ['--from', tube.neutral, '--to', tube.target, '--frames', '12', '--align', 'none', '--ease', 'smooth'];
    const ctx = quietContext(core);
    expect(await command.run([...args, '--shot', shot, '--shot-fps', '15', '--match-frames', '5', '--out', out, '--report', report], ctx)).toBe(0);
    expect(ctx.lines.join('\n')).toMatch(/the last 5 frames take on the velocity of .*shot-target.obj \(shot at 15 fps\)/);
    const r = JSON.parse(readFileSync(report, 'utf8'));
    expect(r.velocityMatch).toMatchObject({ shotFps: 15, frames: 5 });
    expect(r.velocityMatch.lastStepMismatch).toBeLessThan(0.03);
    expect(r.parameters).toMatchObject({ shot, shotFps: 15, matchFrames: 5 });
    expect(r.summary.stepRatio).toBeLessThanOrEqual(3);
    // The shot's first step, twice over (15 fps shot, 30 fps pre-roll), is the last pre-roll step.
    const obj = (f) => { const a = core.loadAsset(readFileSync(join(dir, 'seq', `p.${f}.obj`)), 'p.obj').asset; const m = a.mesh(0); a.dispose(); return m.positions; };
    const [p11, p12] = [obj('11'), obj('12')];
    const shotMesh = (() => { const a = core.loadAsset(readFileSync(shot), 'shot.obj').asset; const m = a.mesh(0); a.dispose(); return m.positions; })();
    const lastStep = p12.map((x, i) => x - p11[i]);
    const shotStep = shotMesh.map((x, i) => 2 * (x - p12[i]));
    expect(mismatch(lastStep, shotStep)).toBeLessThan(0.03);
    expect(await command.run(['--replay', report, '--out', join(dir, 'again', 'p.%02d.obj')], quietContext(core))).toBe(0);
    expect(Buffer.compare(readFileSync(join(dir, 'again', 'p.11.obj')), readFileSync(join(dir, 'seq', 'p.11.obj')))).toBe(0);
  });
});

describe('velocity match on the mannequin walk', () => {
  // The walk's fastest vertex (a foot) moves 12 cm per frame: the last step is that by design, so the
  // continuity rule holds for a pre-roll whose own steps are not far below it (12 frames: ratio 1.9;
  // 24 frames: 3.6, the shot's foot outpaces the pre-roll's median step more than 3 times).
  it('the rest pose meets walk frame 0 moving as from frame 0 to frame 1', () => {
    const s = core.sample('walk');
    const fps = s.asset.info.clips[0].fps;
    const mesh = s.asset.mesh(0);
    const [f0, f1] = [0, 1].map((f) => skinAssetMesh(core, s.asset, 0, 0, f).positions);
    s.asset.dispose();
    const options = { neutral: mesh.positions, triangles: mesh.indices, target: f0, frames: 12, ease: 'smooth' };
    const sequence = (extra) => {
      const r = createPreroll(core, { ...options, ...extra });
      if (!r.ok) throw new Error(r.error);
      const seq = r.preroll.sequence('poisson', { crossings: false });
      r.preroll.dispose();
      return seq;
    };
    const shot = f1.map((x, i) => x - f0[i]); // the pre-roll at the walk's fps: one shot frame per step
    const plain = sequence({});
    const matched = sequence({ shotNext: f1, shotStep: 1 });
    const count = f0.length;
    const before = mismatch(step(plain.positions, 12, count), shot);
    const after = mismatch(step(matched.positions, 12, count), shot);
    console.log(`mannequin walk at ${fps} fps: last-step mismatch ${(before * 100).toFixed(1)}% -> ${(after * 100).toFixed(2)}%, step ratio ${plain.stepRatio.toFixed(2)} -> ${matched.stepRatio.toFixed(2)}`);
    expect(before).toBeGreaterThan(0.5);
    expect(after).toBeLessThan(0.03);
    expect(maxDistance(matched.positions.subarray(12 * count), f0)).toBeLessThan(1e-5 * bboxDiagonal(f0));
    expect(matched.stepRatio).toBeLessThanOrEqual(3);
  });
});
