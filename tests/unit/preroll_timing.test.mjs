// Shot frame numbers and settling (issue 17): `--end-frame F` numbers the written frames so the
// target, the shot's first frame, carries F; `settle` brings the pre-roll to rest at the target.
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { CliError } from '../../wasm/js/cli-context.mjs';
import * as command from '../../wasm/js/commands/preroll.mjs';
import { createPreroll, makeTube } from '../../wasm/js/preroll.mjs';
import { quietContext, writeTubeObjs } from './run_fixtures.mjs';
import { bboxDiagonal, maxDistance } from './geometry.mjs';

const core = await loadCore();

function objPositions(path) {
  const r = core.loadAsset(readFileSync(path), 'f.obj');
  const m = r.asset.mesh(0);
  r.asset.dispose();
  return m.positions;
}

describe('rigless preroll --end-frame', () => {
  it('--frames 24 --end-frame 1001 writes name.0977.obj .. name.1001.obj, the target last, and reports the range', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'rigless-endframe-'));
    const tube = writeTubeObjs(core, dir, { bend: 60 });
    const out = join(dir, 'seq', 'cloth.%04d.obj');
    const report = join(dir, 'report.json');
    const ctx = quietContext(core);
    const args = ['--from', tube.neutral, '--to', tube.target, '--frames', '24', '--align', 'none', '--end-frame', '1001', '--out', out, '--report', report];
    expect(await command.run(args, ctx)).toBe(0);
    expect(ctx.lines.join('\n')).toMatch(/wrote 25 frames .*cloth\.0977\.obj \.\. .*cloth\.1001\.obj/);
    for (let n = 977; n <= 1001; n++) expect(existsSync(join(dir, 'seq', `cloth.${String(n).padStart(4, '0')}.obj`))).toBe(true);
    expect(existsSync(join(dir, 'seq', 'cloth.0976.obj'))).toBe(false);
    expect(existsSync(join(dir, 'seq', 'cloth.0000.obj'))).toBe(false);
    const target = objPositions(tube.target);
    expect(maxDistance(objPositions(join(dir, 'seq', 'cloth.1001.obj')), target)).toBeLessThan(1e-5 * bboxDiagonal(target));
    expect(maxDistance(objPositions(join(dir, 'seq', 'cloth.0977.obj')), objPositions(tube.neutral))).toBeLessThan(1e-5 * bboxDiagonal(target));
    const r = JSON.parse(readFileSync(report, 'utf8'));
    expect(r.frameNumbers).toEqual({ first: 977, last: 1001 });
    expect(r.perFrame[0]).toMatchObject({ frame: 0, number: 977 });
    expect(r.perFrame[24]).toMatchObject({ frame: 24, number: 1001 });
    expect(r.parameters.endFrame).toBe(1001);
    // The replay writes the same numbered files.
    expect(await command.run(['--replay', report, '--out', join(dir, 'again', 'cloth.%04d.obj')], quietContext(core))).toBe(0);
    expect(Buffer.compare(readFileSync(join(dir, 'again', 'cloth.0990.obj')), readFileSync(join(dir, 'seq', 'cloth.0990.obj')))).toBe(0);
  });

  it('without it the frames are numbered 0..N; a first number below 0 is refused', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'rigless-endframe-'));
    const tube = writeTubeObjs(core, dir, { bend: 30 });
    const report = join(dir, 'r.json');
    expect(await command.run(['--from', tube.neutral, '--to', tube.target, '--frames', '4', '--out', join(dir, 'p.%02d.obj'), '--report', report], quietContext(core))).toBe(0);
    expect(existsSync(join(dir, 'p.00.obj')) && existsSync(join(dir, 'p.04.obj'))).toBe(true);
    expect(JSON.parse(readFileSync(report, 'utf8')).frameNumbers).toEqual({ first: 0, last: 4 });
    const run = (extra) => command.run(['--from', tube.neutral, '--to', tube.target, '--frames', '4', '--out', join(dir, 'q.%02d.obj'), ...extra], quietContext(core));
    await expect(run(['--end-frame', '3'])).rejects.toThrow(/--end-frame 3: the first of the 5 frames would be numbered -1/);
    await expect(run(['--end-frame', 'x'])).rejects.toThrow(CliError);
  });
});

describe('settle', () => {
  const straight = makeTube(core, {});
  const target = makeTube(core, { bend: 90 }).target;
  const N = 24;
  const sequence = (extra) => {
    const r = createPreroll(core, { neutral: straight.positions, triangles: straight.triangles, target, frames: N, align: 'none', ease: 'linear', ...extra });
    if (!r.ok) throw new Error(r.error);
    const s = r.preroll.sequence('poisson', { crossings: false });
    r.preroll.dispose();
    return s;
  };
  const count = target.length;
  const stepAt = (s, f) => maxDistance(s.positions.subarray(f * count, (f + 1) * count), s.positions.subarray((f - 1) * count, f * count));

  it('the last S frames slow down steadily into the target, which is reached at rest, the steps shrinking through them', () => {
    const plain = sequence({});
    const settled = sequence({ settle: 8 });
    const diag = bboxDiagonal(target);
    expect(maxDistance(settled.positions.subarray(N * count), target)).toBeLessThan(1e-5 * diag);
    // Without settling the last step is as large as any; with it, a small fraction of the steps
    // before the settle, which decrease through it (no jolt where it starts).
    const cruise = Math.max(...Array.from({ length: N - 8 }, (_, i) => stepAt(settled, i + 1)));
    console.log(`settle 8: last step ${(stepAt(plain, N) / diag).toExponential(2)} -> ${(stepAt(settled, N) / diag).toExponential(2)} of the diagonal (largest before the settle ${(cruise / diag).toExponential(2)})`);
    expect(stepAt(plain, N)).toBeGreaterThan(0.9 * stepAt(plain, 4));
    expect(stepAt(settled, N)).toBeLessThan(0.1 * cruise);
    for (let f = N - 7; f <= N; f++) expect(stepAt(settled, f)).toBeLessThan(stepAt(settled, f - 1));
  });

  it('is refused with the shot velocity match, and beyond the frames after the hold', () => {
    const next = makeTube(core, { bend: 94 }).target;
    const base = { neutral: straight.positions, triangles: straight.triangles, target, frames: N, align: 'none' };
    expect(createPreroll(core, { ...base, settle: 4, shotNext: next }).error).toMatch(/settle brings the pre-roll to rest.*give one of them/);
    expect(createPreroll(core, { ...base, hold: 4, settle: 21 }).error).toMatch(/settle must be in 0..20/);
    expect(createPreroll(core, { ...base, settle: 1.5 }).error).toMatch(/settle must be a whole number/);
  });
});
