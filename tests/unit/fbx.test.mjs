// FBX import through ufbx on the real files of ../shared/data/fbx: joints, clips and frame counts
// against what the file's own bytes say (fbx_oracle.mjs), units and axes, blend shapes, the two
// formats of one scene agreeing, FBX -> GLB -> re-import, the CLI, and corrupt files.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { validateBytes } from 'gltf-validator';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { dataPath, readData } from './data.mjs';
import { fbxBoneNames, fbxFrameRate, fbxStacks } from './fbx_oracle.mjs';

const fbxFiles = [
  'fbx/quaternius_Male_Casual.fbx',
  'fbx/ufbx_blender440_shape_weight_anim_7400_binary.fbx',
  'fbx/ufbx_max2009_cube_anim_6100_ascii.fbx',
  'fbx/ufbx_max_transformed_skin_7500_ascii.fbx',
  'fbx/ufbx_maya_blend_shape_cube_7700_ascii.fbx',
  'fbx/ufbx_maya_game_sausage_6100_ascii_wiggle.fbx',
  'fbx/ufbx_maya_game_sausage_7500_binary_wiggle.fbx',
];
const hasFbx = fbxFiles.every((f) => existsSync(dataPath(f)));
if (!hasFbx) console.warn(`\n*** ../shared/data/fbx is incomplete: the FBX tests are SKIPPED ***\n`);

const cli = new URL('../../wasm/js/cli.mjs', import.meta.url).pathname;
const rigless = (...args) => spawnSync(process.execPath, [cli, ...args], { encoding: 'utf8' });
const tmp = mkdtempSync(join(tmpdir(), 'rigless-fbx-'));
const maxAbsDiff = (a, b) => a.reduce((m, v, i) => Math.max(m, Math.abs(v - b[i])), 0);

let core;
beforeAll(async () => {
  core = await loadCore();
});
function load(bytes, name, options) {
  const r = core.loadAsset(bytes, name, options);
  if (!r.ok) throw new Error(r.error);
  return r.asset;
}

describe.skipIf(!hasFbx)('FBX files read as the file says', () => {
  it.each(fbxFiles)('%s: bones, animation stacks and their frame counts', (file) => {
    const bytes = readData(file);
    const asset = load(bytes, file);
    const { info } = asset;
    expect(info.format).toBe('fbx');
    // Every LimbNode of the file is a joint; the only other joints are the ancestors a note names.
    const bones = fbxBoneNames(bytes);
    for (const b of bones) expect(info.jointNames).toContain(b);
    const ancestors = info.notes.join('\n').match(/ancestor node\(s\) became joints [^:]*: (.*)/)?.[1].split(', ') ?? [];
    if (bones.length) expect(info.jointNames.length).toBe(bones.length + ancestors.length);
    // One clip per stack (take), named as in the file, frames = its span at the file's frame rate.
    const fps = fbxFrameRate(bytes);
    const stacks = fbxStacks(bytes);
    expect(stacks.length).toBeGreaterThan(0);
    expect(info.clips.map((c) => c.name).sort()).toEqual(stacks.map((s) => s.name).sort());
    for (const s of stacks) {
      const clip = info.clips.find((c) => c.name === s.name);
      expect(clip.fps).toBeCloseTo(fps, 4);
      expect(clip.frames, s.name).toBe(Math.round(s.seconds * fps) + 1);
    }
    expect(info.notes.join('\n')).toMatch(/units: the file says .* m per unit/);
    expect(info.notes.join('\n')).toMatch(/axes: the file's up is .*converted to \+Y up/);
    asset.dispose();
  });

  it('Male_Casual: 42 bones, 11 stacks with Man_Walk, a skinned mesh; 4.84 m tall as its units say, with a note', () => {
    const asset = load(readData(fbxFiles[0]), 'm.fbx');
    const { info } = asset;
    expect(fbxBoneNames(readData(fbxFiles[0]))).toHaveLength(42);
    expect(info.clips).toHaveLength(11);
    expect(info.clips.map((c) => c.name)).toContain('HumanArmature|Man_Walk');
    const m = asset.mesh(0);
    expect(m.skinJoints.length).toBe(m.positions.length / 3 * 4);
    let lo = Infinity, hi = -Infinity;
    for (let i = 1; i < m.positions.length; i += 3) (lo = Math.min(lo, m.positions[i])), (hi = Math.max(hi, m.positions[i]));
    expect(hi - lo).toBeCloseTo(4.84, 2);
    expect(info.notes.join('\n')).toMatch(/figure is 4.84 m tall .*UnitScaleFactor may be wrong/);
    // A unit scale replaces the file's: 1 file unit = 3.7 mm makes it 1.79 m.
    const scaled = load(readData(fbxFiles[0]), 'm.fbx', { unitScale: 0.0037 });
    const p = scaled.mesh(0).positions;
    for (let i = 0; i < p.length; i++) expect(Math.abs(p[i] - m.positions[i] * 0.37)).toBeLessThan(1e-5);
    expect(scaled.info.notes.join('\n')).toMatch(/0.0037 m per unit as given/);
    scaled.dispose();
    asset.dispose();
  });

  it('units and axes: the 3ds Max 2009 cube (inches, Z up) is 20 file units x its 1.953 scale tall, in metres along +Y', () => {
    const bytes = readData(fbxFiles[2]);
    const text = new TextDecoder().decode(bytes);
    const vertices = text.match(/Vertices: ([-0-9.,\s]+)/)[1].split(',').map(Number);
    const zs = vertices.filter((_, i) => i % 3 === 2);
    const scaleZ = Number(text.match(/"Lcl Scaling", "Lcl Scaling", "A\+",[^,]*,[^,]*,([-0-9.e]+)/)[1]);
    const unit = Number(text.match(/"UnitScaleFactor", "double", "",([-0-9.e]+)/)[1]) / 100;
    expect(unit).toBeCloseTo(0.0254, 8);
    const asset = load(bytes, 'cube.fbx');
    const ys = asset.mesh(0).positions.filter((_, i) => i % 3 === 1);
    expect(Math.max(...ys) - Math.min(...ys)).toBeCloseTo((Math.max(...zs) - Math.min(...zs)) * scaleZ * unit, 5);
    expect(asset.info.notes.join('\n')).toMatch(/up is \+Z/);
    asset.dispose();
  });

  it('the sausage scene in ASCII 6.1 and binary 7.5 reads the same within 1e-5', () => {
    const a = load(readData(fbxFiles[5]), 'a.fbx'), b = load(readData(fbxFiles[6]), 'b.fbx');
    expect(a.info.jointNames).toEqual(['joint1', 'joint2', 'joint3', 'joint4']);
    expect(b.info.jointNames).toEqual(a.info.jointNames);
    expect(maxAbsDiff(a.restLocal(), b.restLocal())).toBeLessThan(1e-5);
    expect(maxAbsDiff(a.modelPositions(0), b.modelPositions(0))).toBeLessThan(1e-5);
    for (const key of ['positions', 'skinWeights', 'inverseBind']) expect(maxAbsDiff(a.mesh(0)[key], b.mesh(0)[key]), key).toBeLessThan(1e-5);
    // the wiggle moves the tip joint by more than the tolerance: the comparison is not vacuous
    const p = a.modelPositions(0), J = 4, F = a.info.clips[0].frames;
    const tip = (f) => [0, 1, 2].map((k) => p[(f * J + 3) * 3 + k]);
    expect(Math.max(...Array.from({ length: F }, (_, f) => Math.hypot(...tip(f).map((v, k) => v - tip(0)[k]))))).toBeGreaterThan(1e-3);
    a.dispose();
    b.dispose();
  });

  it('blend shapes: each channel a morph target, its weights animated in [0, 1]', () => {
    for (const file of [fbxFiles[1], fbxFiles[4]]) {
      const asset = load(readData(file), file);
      const meshIndex = asset.info.meshes.findIndex((m) => m.morphTargets > 0);
      expect(asset.info.meshes[meshIndex].morphTargets, file).toBe(2);
      const [w] = asset.info.clips[0].morphWeights;
      expect(w.mesh).toBe(meshIndex);
      expect(w.targets).toBe(2);
      for (let t = 0; t < 2; t++) {
        const series = Array.from(w.weights).filter((_, i) => i % 2 === t);
        expect(Math.min(...series)).toBeGreaterThanOrEqual(-1e-6);
        expect(Math.max(...series)).toBeLessThanOrEqual(1 + 1e-6);
        expect(Math.max(...series) - Math.min(...series), `${file} channel ${t}`).toBeGreaterThan(0.1);
      }
      for (const t of asset.mesh(meshIndex).morphTargets) expect(Math.max(...t.deltas.map(Math.abs))).toBeGreaterThan(0);
      asset.dispose();
    }
  });
});

describe.skipIf(!hasFbx)('FBX -> GLB -> re-import', () => {
  it.each(fbxFiles)('%s: a valid GLB that re-imports within 1e-4 m', async (file) => {
    const a = load(readData(file), file);
    const r = a.export('glb');
    expect(r.ok, r.error).toBe(true);
    const report = await validateBytes(r.bytes);
    expect(report.issues.messages.filter((m) => m.severity === 0)).toEqual([]);
    const b = load(r.bytes, 'again.glb');
    expect(b.info.jointNames).toEqual(a.info.jointNames);
    expect(b.info.clips.map((c) => [c.name, c.frames])).toEqual(a.info.clips.map((c) => [c.name, c.frames]));
    for (let c = 0; c < a.info.clips.length && a.info.jointNames.length; c++)
      expect(maxAbsDiff(a.modelPositions(c), b.modelPositions(c)), a.info.clips[c].name).toBeLessThan(1e-4);
    expect(b.info.meshes.length).toBe(a.info.meshes.length);
    for (let m = 0; m < a.info.meshes.length; m++) {
      const [ma, mb] = [a.mesh(m), b.mesh(m)];
      expect(maxAbsDiff(ma.positions, mb.positions)).toBeLessThan(1e-4);
      expect(Array.from(mb.indices)).toEqual(Array.from(ma.indices));
      if (ma.skinWeights) expect(maxAbsDiff(ma.skinWeights, mb.skinWeights)).toBeLessThan(1e-4);
      ma.morphTargets.forEach((t, k) => expect(maxAbsDiff(t.deltas, mb.morphTargets[k].deltas)).toBeLessThan(1e-4));
    }
    a.dispose();
    b.dispose();
  });
});

describe.skipIf(!hasFbx)('rigless with FBX', () => {
  const male = dataPath(fbxFiles[0]);
  it('info lists the stacks; convert writes a GLB', () => {
    const info = rigless('info', male);
    expect(info.status).toBe(0);
    expect(info.stdout).toMatch(/\(fbx\)/);
    expect(info.stdout).toMatch(/HumanArmature\|Man_Walk: 26 frames at 24 fps/);
    const out = join(tmp, 'male.glb');
    const conv = rigless('convert', male, out);
    expect(conv.stderr).toBe('');
    expect(conv.status).toBe(0);
    expect(load(new Uint8Array(readFileSync(out)), 'male.glb').info.clips).toHaveLength(11);
  });

  it("adapts the character's walk onto stairs: GLB on the same skeleton, feet on the ground", () => {
    const out = join(tmp, 'walk-stairs.glb'), report = join(tmp, 'walk-stairs.json');
    const walk = load(readData(fbxFiles[0]), 'm.fbx').info.clips.findIndex((c) => c.name.endsWith('Man_Walk'));
    const r = rigless('adapt', male, '--clip', String(walk), '--terrain', 'stairs:riser=0.17,tread=0.3,count=10', '--out', out, '--report', report);
    expect(r.stderr).toBe('');
    expect(r.status).toBe(0);
    const rep = JSON.parse(readFileSync(report, 'utf8'));
    expect(rep.frames).toBe(26);
    expect(rep.legs.map((l) => l.ankle)).toEqual(['Foot.L', 'Foot.R']);
    expect(rep.contacts.length).toBeGreaterThanOrEqual(2);
    expect(rep.quality.maxSink).toBeLessThan(0.01);
    const adapted = load(new Uint8Array(readFileSync(out)), 'walk-stairs.glb');
    expect(adapted.info.jointNames).toEqual(load(readData(fbxFiles[0]), 'm.fbx').info.jointNames);
    expect(adapted.info.clips[0].frames).toBe(26);
  });
});

describe.skipIf(!hasFbx)('corrupt and truncated FBX: one clear error line, no abort', () => {
  const cases = () => {
    const binary = readData(fbxFiles[6]), ascii = readData(fbxFiles[5]);
    const flipped = (bytes, at) => {
      const c = bytes.slice();
      c[at] ^= 0xff;
      return c;
    };
    return [
      ['binary truncated to half', binary.slice(0, binary.length >> 1)],
      ['binary truncated after the header', binary.slice(0, 40)],
      ...[0.25, 0.5, 0.75].map((f) => [`ASCII truncated to ${f * 100}%`, ascii.slice(0, Math.floor(ascii.length * f))]),
      ['binary magic and garbage', new Uint8Array([...new TextEncoder().encode('Kaydara FBX Binary  \0'), 0x1a, 0, 0xe8, 3, 0, 0, 0xff, 0xff, 0xff, 0x7f, 1, 2, 3])],
      ['ASCII header and garbage', new TextEncoder().encode('; FBX 7.4.0 project file\nObjects: {{{ "unterminated\n')],
      ...[0.1, 0.3, 0.5, 0.7, 0.9].map((f) => [`binary with a byte flipped at ${f * 100}%`, flipped(binary, Math.floor(binary.length * f))]),
    ];
  };
  it('each is a clean error value (or, for a flipped byte that only changes a value, a valid asset)', () => {
    for (const [what, bytes] of cases()) {
      const r = core.loadAsset(bytes, 'bad.fbx');
      expect(core.broken, what).toBe(false);
      if (what.includes('flipped') && r.ok) {
        r.asset.dispose();
        continue;
      }
      expect(r.ok, what).toBe(false);
      expect(r.error, what).toMatch(/^bad\.fbx: \S/);
      expect(r.error.split('\n'), what).toHaveLength(1);
    }
  });

  it('the CLI exits 2 with one line for a truncated FBX', () => {
    const path = join(tmp, 'cut.fbx');
    const binary = readData(fbxFiles[6]);
    writeFileSync(path, binary.slice(0, binary.length >> 1));
    const r = rigless('info', path);
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/^rigless: error: .*cut\.fbx: FBX: /);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
  });
});
