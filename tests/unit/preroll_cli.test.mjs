// `rigless preroll` end to end on files (OBJ in, OBJ sequence / GLB / report out), and the
// pre-roll on the real MakeHuman mesh with one of its own targets.
import { mkdtempSync, readFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { CliError, makeContext } from '../../wasm/js/cli-context.mjs';
import * as command from '../../wasm/js/commands/preroll.mjs';
import { createPreroll, makeTube } from '../../wasm/js/preroll.mjs';
import { hasData, readData } from './data.mjs';

const core = await loadCore();
const dir = mkdtempSync(join(tmpdir(), 'rigless-preroll-'));

function quietContext() {
  const ctx = makeContext(core);
  ctx.lines = [];
  ctx.log = (text) => ctx.lines.push(text);
  return ctx;
}

function maxDistance(a, b) {
  let worst = 0;
  for (let i = 0; i < a.length; i += 3) worst = Math.max(worst, Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]));
  return worst;
}

function firstMesh(bytes, name) {
  const r = core.loadAsset(bytes, name);
  if (!r.ok) throw new Error(r.error);
  const m = r.asset.mesh(0);
  const info = r.asset.info;
  r.asset.dispose();
  return { ...m, info };
}

// Tube shapes written as OBJ files through the core's exporter.
function writeTube(ctx, name, bend, twist) {
  const t = makeTube(core, { bend, twist });
  const p = createPreroll(core, { neutral: t.positions, triangles: t.triangles, target: t.target, frames: 1, align: 'none' });
  const path = join(dir, name);
  ctx.writeOutput(path, p.preroll.exportObj(1, 'poisson', name).bytes);
  p.preroll.dispose();
  return { path, t };
}

describe('rigless preroll', () => {
  it('writes an OBJ sequence whose ends are the aligned neutral and the target, and a report', async () => {
    const ctx = quietContext();
    const neutral = writeTube(ctx, 'neutral.obj', 0, 0);
    const target = writeTube(ctx, 'target.obj', 120, 90);
    const out = join(dir, 'seq', 'tube.%04d.obj');
    const report = join(dir, 'report.json');
    const code = await command.run(
      ['--from', neutral.path, '--to', target.path, '--frames', '12', '--align', 'none', '--out', out, '--report', report],
      ctx,
    );
    expect(code).toBe(0);
    for (let f = 0; f <= 12; f++) expect(existsSync(join(dir, 'seq', `tube.${String(f).padStart(4, '0')}.obj`))).toBe(true);
    const last = firstMesh(readFileSync(join(dir, 'seq', 'tube.0012.obj')), 'tube.0012.obj');
    const goal = firstMesh(readFileSync(target.path), 'target.obj');
    expect(maxDistance(last.positions, goal.positions)).toBeLessThan(1e-5 * 10);
    const first = firstMesh(readFileSync(join(dir, 'seq', 'tube.0000.obj')), 'tube.0000.obj');
    expect(maxDistance(first.positions, neutral.t.positions)).toBeLessThan(1e-5 * 10);

    const r = JSON.parse(readFileSync(report, 'utf8'));
    expect(r.perFrame).toHaveLength(13);
    expect(r.summary.areaP95).toBeLessThan(0.125);
    expect(r.linearBaseline.areaP95).toBeGreaterThan(5 * r.summary.areaP95);
    expect(r.timings.factorSeconds).toBeGreaterThan(0);
    expect(r.timings.secondsPerFrame).toBeGreaterThan(0);
    expect(r.perFrame[6].volumeDeviation).toBeLessThan(r.perFrame[6].volumeDeviation + 1); // finite
    expect(Number.isFinite(r.perFrame[6].volumeDeviation)).toBe(true);
    // Faces near pi: the proposed intermediate shape is added by default, and the report shows its gain.
    expect(r.givenKeyFrames).toEqual([0, 12]);
    expect(r.proposals).toHaveLength(1);
    expect(r.keyFrames).toEqual([0, r.proposals[0].frame, 12]);
    expect(r.proposals[0].areaP95After).toBeLessThan(r.proposals[0].areaP95Before);
    expect(r.summary.areaP95).toBeLessThan(r.withoutProposals.areaP95);
    expect(ctx.lines.join('\n')).toMatch(/passing through a proposed intermediate shape at frame \d+/);
    // Volume kept by default; self-crossing frames listed (none on the default path).
    expect(r.summary.volumeDeviationMax).toBeLessThan(0.001);
    expect(r.selfIntersections).toEqual([]);
  });

  it('--volume free is the paper solve; --path shortest on a 150° bend reports the frames that cross', async () => {
    const ctx = quietContext();
    const neutral = writeTube(ctx, 'n5.obj', 0, 0);
    const target = writeTube(ctx, 't5.obj', 150, 0);
    const report = join(dir, 'cross.json');
    const args = ['--from', neutral.path, '--to', target.path, '--frames', '20', '--align', 'none', '--path', 'shortest', '--volume', 'free', '--intermediates', 'none'];
    expect(await command.run([...args, '--out', join(dir, 'c.glb'), '--report', report], ctx)).toBe(0);
    const r = JSON.parse(readFileSync(report, 'utf8'));
    expect(r.summary.volumeDeviationMax).toBeGreaterThan(0.1); // the table's 17%
    expect(r.selfIntersections.length).toBeGreaterThan(2);
    expect(r.selfIntersections[0].pairs).toBeGreaterThan(0);
    expect(ctx.lines.join('\n')).toMatch(/warning: frame \d+: \d+ triangle pairs cross/);
    await expect(command.run([...args.slice(0, -2), '--volume', 'some', '--out', join(dir, 'd.glb')], ctx)).rejects.toThrow(/volume must be keep or free/);
    await expect(command.run([...args, '--fps', '0', '--out', join(dir, 'd.glb')], ctx)).rejects.toThrow(/--fps must be/);
  });

  it('writes a GLB with one morph target per frame that imports back', async () => {
    const ctx = quietContext();
    const neutral = writeTube(ctx, 'n2.obj', 0, 0);
    const target = writeTube(ctx, 't2.obj', 90, 0);
    const out = join(dir, 'tube.glb');
    expect(await command.run(['--from', neutral.path, '--to', target.path, '--frames', '8', '--align', 'none', '--fps', '24', '--out', out], ctx)).toBe(0);
    const m = firstMesh(readFileSync(out), 'tube.glb');
    expect(m.morphTargets).toHaveLength(8);
    // --fps sets the morph-weight animation's rate: frames 0..8 last 8 / 24 s.
    expect(m.info.clips[0].duration).toBeCloseTo(8 / 24, 5);
    expect(ctx.lines.join('\n')).toMatch(/animated at 24 fps/);
    // Base + last morph target = the target.
    const d = m.morphTargets[7].deltas;
    const end = m.positions.map((x, i) => x + d[i]);
    expect(maxDistance(end, target.t.target)).toBeLessThan(1e-4);
  });

  it('warns about faces rotating near pi and proposes an intermediate shape that fixes the paper path', async () => {
    const ctx = quietContext();
    const neutral = writeTube(ctx, 'n3.obj', 0, 0);
    const target = writeTube(ctx, 't3.obj', 0, 200);
    const proposal = join(dir, 'proposed.obj');
    const args = ['--from', neutral.path, '--to', target.path, '--frames', '20', '--align', 'none', '--path', 'shortest', '--intermediates', 'none'];
    expect(await command.run([...args, '--out', join(dir, 'a.glb'), '--propose', proposal, '--report', join(dir, 'a.json')], ctx)).toBe(0);
    expect(ctx.lines.join('\n')).toMatch(/warning: frames 0..20: \d+ faces rotate near pi/);
    expect(existsSync(proposal)).toBe(true);
    const frame = /proposed intermediate shape for frame (\d+), area deviation p95 [\d.]+ -> [\d.]+ by rigid fitting \(use --via/.exec(ctx.lines.join('\n'))[1];
    const before = JSON.parse(readFileSync(join(dir, 'a.json'), 'utf8')).summary.areaP95;
    expect(await command.run([...args, '--via', `${proposal}@${frame}`, '--out', join(dir, 'b.glb'), '--report', join(dir, 'b.json')], ctx)).toBe(0);
    const after = JSON.parse(readFileSync(join(dir, 'b.json'), 'utf8')).summary.areaP95;
    expect(after).toBeLessThan(before / 2.5);
  });

  it('fails cleanly (CliError → exit 2) on mismatched topology, bad frames and bad flags', async () => {
    const ctx = quietContext();
    const neutral = writeTube(ctx, 'n4.obj', 0, 0);
    const coarse = makeTube(core, { segments: 16, rings: 10 });
    const p = createPreroll(core, { neutral: coarse.positions, triangles: coarse.triangles, target: coarse.positions, frames: 1 });
    const other = join(dir, 'coarse.obj');
    ctx.writeOutput(other, p.preroll.exportObj(0).bytes);
    p.preroll.dispose();
    const run = (args) => command.run(args, ctx);
    const base = ['--from', neutral.path, '--out', join(dir, 'x.glb')];
    await expect(run([...base, '--to', other, '--frames', '5'])).rejects.toThrow(/target has \d+ vertices but the neutral has \d+/);
    await expect(run([...base, '--to', neutral.path, '--frames', '0'])).rejects.toThrow(/frames must be at least 1/);
    await expect(run([...base, '--to', neutral.path, '--frames', 'ten'])).rejects.toThrow(/--frames must be a whole number/);
    await expect(run([...base, '--to', neutral.path, '--frames', '5', '--via', `${neutral.path}@5`])).rejects.toThrow(/intermediate frames must lie in 1..4/);
    await expect(run([...base, '--to', neutral.path, '--frames', '5', '--via', neutral.path])).rejects.toThrow(/expected SHAPE@FRAME/);
    await expect(run([...base, '--to', join(dir, 'missing.obj'), '--frames', '5'])).rejects.toThrow(/no such file/);
    await expect(run([...base, '--to', neutral.path, '--frames', '5', '--align', '1,2'])).rejects.toThrow(/--align must be/);
    await expect(run(['--from', neutral.path, '--to', neutral.path, '--frames', '5', '--out', join(dir, 'x.obj')])).rejects.toThrow(/frame pattern/);
    await expect(run([...base, '--to', neutral.path])).rejects.toThrow(CliError);
  });
});

// MakeHuman's base mesh (decimetres) and its mouth-open target: two shapes of one topology.
describe('real mesh: MakeHuman body', () => {
  it.skipIf(!hasData)('interpolates the body exactly at both ends, smoothly, keeping area and volume', () => {
    const text = new TextDecoder().decode(readData('meshes/makehuman_base.obj'));
    const offsets = new Map();
    for (const line of new TextDecoder().decode(readData('meshes/makehuman_targets/expression_units_caucasian_mouth-open.target')).split('\n')) {
      const f = line.trim().split(/\s+/);
      if (f.length === 4 && !line.startsWith('#')) offsets.set(Number(f[0]), f.slice(1).map(Number));
    }
    expect(offsets.size).toBeGreaterThan(1000);
    let v = 0;
    const moved = text
      .split('\n')
      .map((line) => {
        if (!line.startsWith('v ')) return line;
        const d = offsets.get(v++);
        if (!d) return line;
        const p = line.trim().split(/\s+/).slice(1, 4).map(Number);
        return `v ${p[0] + d[0]} ${p[1] + d[1]} ${p[2] + d[2]}`;
      })
      .join('\n');
    const load = (bytes, name) => {
      const r = core.loadAsset(bytes, name);
      if (!r.ok) throw new Error(r.error);
      const i = r.asset.info.meshes.findIndex((m) => m.name === 'body');
      const m = r.asset.mesh(i);
      r.asset.dispose();
      return m;
    };
    const neutral = load(new TextEncoder().encode(text), 'makehuman_base.obj');
    const target = load(new TextEncoder().encode(moved), 'mouth_open.obj');
    expect(neutral.positions.length / 3).toBe(13380);
    expect(maxDistance(neutral.positions, target.positions)).toBeGreaterThan(0.01);
    const r = createPreroll(core, {
      neutral: neutral.positions, triangles: neutral.indices, target: target.positions, targetTriangles: target.indices, frames: 10,
    });
    if (!r.ok) throw new Error(r.error);
    const p = r.preroll;
    let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < target.positions.length; i += 3)
      for (let k = 0; k < 3; k++) (lo[k] = Math.min(lo[k], target.positions[i + k])), (hi[k] = Math.max(hi[k], target.positions[i + k]));
    const diag = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    expect(maxDistance(p.frame(10).positions, target.positions)).toBeLessThan(1e-5 * diag);
    const poisson = p.sequence('poisson');
    // A local deformation (the mouth opens): faces keep the linear interpolation of their areas
    // within a few percent, the enclosed volume within 1%, and the motion has no jumps.
    expect(poisson.areaP95).toBeLessThan(0.05);
    expect(poisson.volumeDeviationMax).toBeLessThan(0.01);
    expect(poisson.stepRatio).toBeLessThan(3);
    p.dispose();
  });
});
