import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, existsSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { dataPath, hasData } from './data.mjs';

const cli = new URL('../../wasm/js/cli.mjs', import.meta.url).pathname;
export const rigless = (...args) => spawnSync(process.execPath, [cli, ...args], { encoding: 'utf8' });
const tmp = mkdtempSync(join(tmpdir(), 'rigless-cli-'));

describe('rigless CLI', () => {
  it('--help prints usage with every command and exits 0', () => {
    const r = rigless('--help');
    expect(r.status).toBe(0);
    expect(r.stdout).toMatch(/usage: rigless <command>/);
    expect(r.stdout).toMatch(/info/);
    expect(r.stdout).toMatch(/convert/);
    expect(rigless('info', '--help').stdout).toMatch(/usage: rigless info FILE/);
  });

  it.each([
    ['missing file', ['info', join(tmp, 'nope.bvh')], /no such file/],
    ['unknown command', ['frobnicate'], /unknown command 'frobnicate'/],
    ['unknown option', ['info', '--bogus', 'x'], /unknown option --bogus/],
    ['garbage file', ['info', 'GARBAGE'], /unknown format/],
    ['empty file', ['info', 'EMPTY'], /empty/],
    ['truncated BVH', ['info', 'TRUNC'], /trunc\.bvh/],
  ])('%s exits 2 with one error line and no stack trace', (_, args, message) => {
    writeFileSync(join(tmp, 'garbage.bin'), Buffer.from([0, 1, 2, 3, 4, 5]));
    writeFileSync(join(tmp, 'empty.bvh'), '');
    writeFileSync(join(tmp, 'trunc.bvh'), 'HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0');
    const files = { GARBAGE: join(tmp, 'garbage.bin'), EMPTY: join(tmp, 'empty.bvh'), TRUNC: join(tmp, 'trunc.bvh') };
    const r = rigless(...args.map((a) => files[a] ?? a));
    expect(r.status).toBe(2);
    const lines = r.stderr.trim().split('\n');
    expect(lines).toHaveLength(1);
    expect(lines[0]).toMatch(/^rigless: error: /);
    expect(lines[0]).toMatch(message);
  });

  it('convert refuses an unknown output extension and writes nothing', () => {
    writeFileSync(join(tmp, 'x.bvh'), 'HIERARCHY\n');
    const r = rigless('convert', join(tmp, 'x.bvh'), join(tmp, 'out.xyz'));
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/cannot write '\.xyz'/);
    expect(readdirSync(tmp).some((f) => f.startsWith('out.'))).toBe(false);
    expect(existsSync(join(tmp, 'out.xyz'))).toBe(false);
  });

  it.skipIf(!hasData)('info reads a real CMU BVH: joints, frames, fps, units, height', () => {
    const r = rigless('info', dataPath('mocap/cmu_02_01_walk.bvh'), '--json');
    expect(r.status, r.stderr).toBe(0);
    const info = JSON.parse(r.stdout);
    expect(info.format).toBe('bvh');
    expect(info.jointNames).toHaveLength(38);
    expect(info.clips[0].frames).toBe(344);
    expect(info.clips[0].fps).toBeCloseTo(120, 1);
    expect(info.unitScale).toBeCloseTo(0.056444, 5);
    expect(info.figureHeight).toBeGreaterThan(1.3);
    expect(info.figureHeight).toBeLessThan(1.9);
    const text = rigless('info', dataPath('mocap/cmu_02_01_walk.bvh'));
    expect(text.stdout).toMatch(/joints: 38/);
    expect(text.stdout).toMatch(/344 frames at 120 fps/);
  });

  it.skipIf(!hasData)('convert BVH → GLB → BVH keeps joint names, frames and the figure', () => {
    const glb = join(tmp, 'walk.glb');
    const bvh = join(tmp, 'walk.bvh');
    expect(rigless('convert', dataPath('mocap/cmu_02_01_walk.bvh'), glb).status).toBe(0);
    expect(rigless('convert', glb, bvh).status).toBe(0);
    const a = JSON.parse(rigless('info', dataPath('mocap/cmu_02_01_walk.bvh'), '--json').stdout);
    const b = JSON.parse(rigless('info', glb, '--json').stdout);
    const c = JSON.parse(rigless('info', bvh, '--json').stdout);
    expect(b.format).toBe('glb');
    expect([...b.jointNames].sort()).toEqual([...a.jointNames].sort());
    expect([...c.jointNames].sort()).toEqual([...a.jointNames].sort());
    expect(c.unitScale).toBe(1); // our BVH is in metres and re-imports as such
    for (const x of [b, c]) {
      expect(x.clips[0].frames).toBe(344);
      expect(x.figureHeight).toBeCloseTo(a.figureHeight, 4);
    }
  });

  it('built-in samples are CLI inputs: sample:walk converts to GLB and OBJ', () => {
    const glb = join(tmp, 'sample.glb');
    const obj = join(tmp, 'sample.obj');
    expect(rigless('convert', 'sample:walk', glb).status).toBe(0);
    expect(rigless('convert', 'sample:walk', obj).status).toBe(0);
    const walk = JSON.parse(rigless('info', 'sample:walk', '--json').stdout);
    const fromGlb = JSON.parse(rigless('info', glb, '--json').stdout);
    const fromObj = JSON.parse(rigless('info', obj, '--json').stdout);
    expect(walk.jointNames).toContain('LeftHeel');
    expect(fromGlb.jointNames).toEqual(walk.jointNames);
    expect(fromGlb.clips[0].frames).toBe(walk.clips[0].frames);
    expect(fromGlb.meshes[0].skinned).toBe(true);
    expect(fromObj.meshes[0].triangles).toBe(walk.meshes[0].triangles);
    const unknown = rigless('info', 'sample:nope');
    expect(unknown.status).toBe(2);
    expect(unknown.stderr).toMatch(/sample 'nope'/);
  });
});
