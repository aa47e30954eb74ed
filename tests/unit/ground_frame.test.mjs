// A ground file that comes Z-up or in centimetres (a 3ds Max or Maya OBJ): `rigless adapt` warns,
// naming the suspected axis and unit, and `--terrain-up z --terrain-unit-scale 0.01` converts it
// so the result equals the one on the same ground written Y-up in metres. The grounds are the
// stairs preset laid along the CMU walk, written by the test in each frame.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { groundFromAsset, groundFromPreset, placePreset } from '../../wasm/js/terrain.mjs';
import { dataPath, hasData } from './data.mjs';

const cli = new URL('../../wasm/js/cli.mjs', import.meta.url).pathname;
const rigless = (...args) => spawnSync(process.execPath, [cli, ...args], { encoding: 'utf8' });
const tmp = mkdtempSync(join(tmpdir(), 'rigless-ground-frame-'));
const walk = dataPath('mocap/cmu_02_01_walk.bvh');

// The ground's triangles as OBJ, each vertex mapped by `to` from metres, +Y up.
function writeObj(path, mesh, to) {
  const { positions: p, indices } = mesh;
  const lines = [];
  for (let i = 0; i < p.length; i += 3) lines.push(`v ${to(p[i], p[i + 1], p[i + 2]).map((x) => x.toPrecision(9)).join(' ')}`);
  for (let i = 0; i < indices.length; i += 3) lines.push(`f ${indices[i] + 1} ${indices[i + 1] + 1} ${indices[i + 2] + 1}`);
  writeFileSync(path, lines.join('\r\n') + '\r\n');
}
const frames = {
  'yup-m': (x, y, z) => [x, y, z],
  'zup-m': (x, y, z) => [x, -z, y], // the inverse of Z-up → Y-up (x, y, z) → (x, z, -y)
  'yup-cm': (x, y, z) => [100 * x, 100 * y, 100 * z],
  'zup-cm': (x, y, z) => [100 * x, -100 * z, 100 * y],
};

// The largest joint-position difference (m) between two files' first clips.
function maxJointDifference(core, a, b) {
  const [pa, pb] = [a, b].map((f) => {
    const r = core.loadAsset(new Uint8Array(readFileSync(f)), f, { unitScale: 1 });
    expect(r.ok, r.error).toBe(true);
    const p = r.asset.modelPositions(0);
    r.asset.dispose();
    return p;
  });
  expect(pa.length).toBe(pb.length);
  let d = 0;
  for (let i = 0; i < pa.length; i++) d = Math.max(d, Math.abs(pa[i] - pb[i]));
  return d;
}

describe.skipIf(!hasData)('a Z-up or centimetre ground file', () => {
  let core, reference, stairs;
  beforeAll(async () => {
    core = await loadCore();
    const clip = core.loadAsset(new Uint8Array(readFileSync(walk)), 'walk.bvh').asset;
    const placed = placePreset(core, clip, { kind: 'stairs', riser: 0.17, tread: 0.3, count: 10 }, { ahead: 1 });
    expect(placed.ok).toBe(true);
    const g = groundFromPreset(core, placed.preset);
    stairs = g.ground.mesh();
    g.ground.dispose();
    clip.dispose();
    for (const [name, to] of Object.entries(frames)) writeObj(join(tmp, `${name}.obj`), stairs, to);
    reference = join(tmp, 'yup-m.glb');
    const r = rigless('adapt', walk, '--terrain', join(tmp, 'yup-m.obj'), '--out', reference);
    expect(r.status, r.stderr).toBe(0);
    expect(r.stdout).not.toMatch(/looks Z-up|looks like centimetres/);
  });
  afterAll(() => core?.dispose?.());

  it('Z-up in centimetres is warned about, naming the axis and the unit, and converted by the flags', () => {
    const plain = rigless('adapt', walk, '--terrain', join(tmp, 'zup-cm.obj'), '--out', join(tmp, 'zup-cm-plain.glb'));
    expect(plain.status).toBe(0);
    expect(plain.stdout).toMatch(/warning: the ground looks Z-up \([\d.]+% of its area faces ±Z, [\d.]+% ±Y\): convert it with --terrain-up z/);
    expect(plain.stdout).toMatch(/warning: the ground's relief is 170 m, .*looks like centimetres \(convert it with --terrain-unit-scale 0\.01\)/);

    const out = join(tmp, 'zup-cm.glb'), report = join(tmp, 'zup-cm.json');
    const r = rigless('adapt', walk, '--terrain', join(tmp, 'zup-cm.obj'), '--terrain-up', 'z', '--terrain-unit-scale', '0.01',
      '--out', out, '--report', report);
    expect(r.status, r.stderr).toBe(0);
    expect(r.stdout).toMatch(/note: ground .*zup-cm\.obj turned from Z-up to Y-up and scaled by 0\.01 m\/unit/);
    expect(r.stdout).not.toMatch(/looks Z-up|looks like centimetres|ground lies under/);
    const rep = JSON.parse(readFileSync(report, 'utf8'));
    expect(rep.notes[0]).toMatch(/turned from Z-up to Y-up and scaled by 0\.01/);
    expect(JSON.stringify(rep)).toMatch(/"--terrain-up","z","--terrain-unit-scale","0\.01"/);
    // The same stairs as the Y-up metre file: the same adapted walk. The files differ by the OBJ
    // text's rounding (~1e-6 m), which the adaptation's iterative fits carry to a fraction of a mm.
    expect(maxJointDifference(core, out, reference)).toBeLessThan(5e-4);
  });

  it('Y-up centimetres: the unit warned about, --terrain-unit-scale 0.01 alone gives the metre result', () => {
    const plain = rigless('adapt', walk, '--terrain', join(tmp, 'yup-cm.obj'), '--out', join(tmp, 'yup-cm-plain.glb'));
    expect(plain.stdout).toMatch(/looks like centimetres/);
    expect(plain.stdout).not.toMatch(/looks Z-up/);
    const out = join(tmp, 'yup-cm.glb');
    const r = rigless('adapt', walk, '--terrain', join(tmp, 'yup-cm.obj'), '--terrain-unit-scale', '0.01', '--out', out);
    expect(r.status, r.stderr).toBe(0);
    expect(maxJointDifference(core, out, reference)).toBeLessThan(5e-4);
  });

  it("the page's ground: a Z-up file is turned Y-up by its shape ('auto'), a Y-up one kept", () => {
    for (const [name, conversion] of [['zup-m', 'turned from Z-up to Y-up'], ['yup-m', '']]) {
      const a = core.loadAsset(new Uint8Array(readFileSync(join(tmp, `${name}.obj`))), `${name}.obj`).asset;
      const g = groundFromAsset(core, a, name, { up: 'auto' });
      a.dispose();
      expect(g.ok).toBe(true);
      expect(g.conversion).toBe(conversion);
      expect(g.ground.conversion).toBe(conversion);
      const p = g.ground.mesh().positions;
      g.ground.dispose();
      expect(p.length).toBe(stairs.positions.length);
      let d = 0;
      for (let i = 0; i < p.length; i++) d = Math.max(d, Math.abs(p[i] - stairs.positions[i]));
      expect(d).toBeLessThan(1e-5);
    }
  });

  it.each([
    [['--terrain-up', 'x'], /--terrain-up must be y or z, got 'x'/],
    [['--terrain-unit-scale', '-1'], /--terrain-unit-scale must be a positive number, got '-1'/],
    [['--terrain-unit-scale', 'cm'], /--terrain-unit-scale must be a positive number/],
  ])('bad frame flags %j exit 2 with one line', (flags, message) => {
    const r = rigless('adapt', walk, '--terrain', join(tmp, 'zup-cm.obj'), ...flags, '--out', join(tmp, 'x.glb'));
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(message);
  });

  it('the flags convert a ground file, not a preset', () => {
    const r = rigless('adapt', walk, '--terrain', 'stairs', '--terrain-up', 'z', '--out', join(tmp, 'x.glb'));
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/convert a ground file, not the preset 'stairs'/);
  });
});
