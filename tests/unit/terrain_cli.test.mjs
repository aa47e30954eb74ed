// `rigless adapt`: a real run writes GLB, BVH and a report; bad input exits 2 with one clear line.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { dataPath, hasData } from './data.mjs';

const cli = new URL('../../wasm/js/cli.mjs', import.meta.url).pathname;
const rigless = (...args) => spawnSync(process.execPath, [cli, ...args], { encoding: 'utf8' });
const tmp = mkdtempSync(join(tmpdir(), 'rigless-adapt-'));
const walk = dataPath('mocap/cmu_02_01_walk.bvh');

describe('rigless adapt', () => {
  it.skipIf(!hasData)('adapts a CMU walk to stairs: GLB and BVH with the same joints, and a full report', async () => {
    const out = join(tmp, 'up.glb'), bvh = join(tmp, 'up.bvh'), report = join(tmp, 'up.json');
    const tags = join(tmp, 'tags.json');
    writeFileSync(tags, JSON.stringify([{ point: 'LeftToeBase', first: 100, last: 110, down: true }]));
    const r = rigless('adapt', walk, '--terrain', 'stairs:riser=0.17,tread=0.3,count=10', '--out', out, '--bvh', bvh,
      '--report', report, '--set', 'terrain.blendIn=6', '--set', 'rootHalflife=0.2', '--tags', tags);
    expect(r.stderr).toBe('');
    expect(r.status).toBe(0);
    const rep = JSON.parse(readFileSync(report, 'utf8'));
    expect(rep.params['terrain.blendIn']).toBe(6);
    expect(rep.params['terrain.rootHalflife']).toBeCloseTo(0.2, 6);
    expect(rep.params['terrain.speedThreshold']).toBe(0.5);
    expect(rep.contacts.map((c) => c.joint)).toContain('LeftToeBase');
    expect(rep.contacts.find((c) => c.joint === 'LeftToeBase').ranges.some(([a, b]) => a <= 100 && b >= 110)).toBe(true);
    expect(rep.firstFrame).toBe(1);
    expect(rep.quality.maxSink).toBeLessThan(0.01);
    expect(rep.timingsMs.totalMs).toBeGreaterThan(0);
    const core = await loadCore();
    const input = core.loadAsset(new Uint8Array(readFileSync(walk)), 'walk.bvh').asset;
    for (const [path, name] of [[out, 'up.glb'], [bvh, 'up.bvh']]) {
      const a = core.loadAsset(new Uint8Array(readFileSync(path)), name, { unitScale: 1 });
      expect(a.ok).toBe(true);
      expect(a.asset.info.jointNames).toEqual(input.info.jointNames);
      expect(a.asset.info.clips[0].frames).toBe(input.info.clips[0].frames);
      expect(a.asset.info.clips[0].fps).toBeCloseTo(input.info.clips[0].fps, 3);
      a.asset.dispose();
    }
    input.dispose();
  });

  it('a ground that lies under none of the walk is said so, naming the frames', () => {
    if (!hasData) return;
    const wall = join(tmp, 'wall.obj');
    writeFileSync(wall, 'v 100 0 0\nv 100 1 0\nv 100 0 1\nf 1 2 3\n');
    const report = join(tmp, 'wall.json');
    const r = rigless('adapt', walk, '--terrain', wall, '--out', join(tmp, 'wall.glb'), '--report', report);
    expect(r.status).toBe(0);
    expect(r.stdout + r.stderr).toMatch(/warning: the ground lies under the root on 0 of 344 frames \(none on frames 0-343\)/);
    expect(JSON.parse(readFileSync(report, 'utf8')).notes.some((n) => /^warning: the ground lies under the root/.test(n))).toBe(true);
    // On the flat preset under the whole walk: no such warning.
    const flat = rigless('adapt', walk, '--terrain', 'flat', '--out', join(tmp, 'flat.glb'));
    expect(flat.stdout + flat.stderr).not.toMatch(/ground lies under/);
  });

  it.each([
    ['a missing clip', () => ['adapt', join(tmp, 'none.bvh'), '--terrain', 'flat', '--out', join(tmp, 'x.glb')], /none\.bvh: no such file/],
    ['a parameter out of range', () => ['adapt', walk, '--terrain', 'flat', '--out', join(tmp, 'x.glb'), '--set', 'terrain.stretchMax=9'],
      /terrain\.stretchMax: 9 is outside \[1, 2\]$/m],
    ['an unknown parameter', () => ['adapt', walk, '--terrain', 'flat', '--out', join(tmp, 'x.glb'), '--set', 'bogus=1'], /unknown parameter 'terrain\.bogus'/],
    ['a ground with no triangles', () => ['adapt', walk, '--terrain', join(tmp, 'points.obj'), '--out', join(tmp, 'x.glb')], /no triangles/],
    ['a clip without feet', () => ['adapt', join(tmp, 'blob.bvh'), '--terrain', 'flat', '--out', join(tmp, 'x.glb')], /found 0 foot/],
    ['no --terrain', () => ['adapt', walk, '--out', join(tmp, 'x.glb')], /needs --terrain/],
  ])('%s exits 2 with one clear line', (what, args, message) => {
    if (!hasData && args().includes(walk)) return;
    writeFileSync(join(tmp, 'points.obj'), 'v 0 0 0\nv 1 0 0\nv 0 0 1\n');
    writeFileSync(join(tmp, 'blob.bvh'),
      'HIERARCHY\nROOT Body\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 3\nFrame Time: 0.033333\n0 0 0\n0 0 0\n0 0 0\n');
    const r = rigless(...args());
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/^rigless: error: /);
    expect(r.stderr).toMatch(message);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(existsSync(join(tmp, 'x.glb'))).toBe(false);
  });
});
