// Lenient reading of real files (BVH, glTF, FBX), on copies of ../shared/data mutated here: a
// defect that loses no geometry drops that part with a note and the file loads with the same
// joints, clip and positions as the intact file; a defect that would give wrong geometry (a bad
// vertex index, NaN, a truncated buffer or clip) is refused naming the line or element and why.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { existsSync } from 'node:fs';
import { dataPath, hasData, readData } from './data.mjs';

const text = (bytes) => new TextDecoder().decode(bytes);
const bytesOf = (s) => new TextEncoder().encode(s);
// Each suite needs its one file; where ../shared/data lacks it the suite is skipped (data.mjs says so).
const has = (rel) => hasData && existsSync(dataPath(rel));
const textOf = (rel) => (has(rel) ? text(readData(rel)) : '');
const WALK = 'mocap/cmu_02_01_walk.bvh';
const RIGGED = 'gltf/RiggedSimple.gltf';
const CUBE = 'fbx/ufbx_maya_blend_shape_cube_7700_ascii.fbx';

let core;
beforeAll(async () => {
  core = await loadCore();
});

function load(bytes, name) {
  const r = core.loadAsset(bytes, name);
  const out = r.ok ? { ok: true, info: r.asset.info, local: r.asset.info.clips.length ? r.asset.clipLocal(0) : null, meshes: r.asset.info.meshes.map((_, i) => r.asset.mesh(i)) } : r;
  r.asset?.dispose();
  return out;
}
const maxDiff = (a, b) => {
  expect(a.length).toBe(b.length);
  let d = 0;
  for (let i = 0; i < a.length; i++) d = Math.max(d, Math.abs(a[i] - b[i]));
  return d;
};

describe.skipIf(!has(WALK))('BVH: the CMU walk with defects', () => {
  const walk = textOf(WALK);
  const lf = walk.replace(/\r\n/g, '\n');
  let intact;
  beforeAll(() => {
    intact = load(bytesOf(lf), 'walk.bvh');
    expect(intact.ok).toBe(true);
  });

  it('CRLF line ends and trailing junk load as the intact file', () => {
    const crlf = load(bytesOf(lf.replace(/\n/g, '\r\n')), 'crlf.bvh');
    expect(crlf.ok, crlf.error).toBe(true);
    expect(maxDiff(crlf.local, intact.local)).toBe(0);
    const junk = load(bytesOf(lf + 'END OF CAPTURE\r\n\u0000\u0000'), 'junk.bvh');
    expect(junk.ok, junk.error).toBe(true);
    expect(maxDiff(junk.local, intact.local)).toBe(0);
    const lines = lf.split('\n').length;
    expect(junk.info.notes).toContain(`text after the 344 frames ignored (from line ${lines})`);
  });

  it('scale channels at 1 are skipped with a note; a scale other than 1 is refused', () => {
    // The root's CHANNELS 6 ... gains Xscale Yscale Zscale, and every motion line three values after the root's six.
    const [head, motion] = lf.split('MOTION\n');
    const scaledHead = head.replace(/(CHANNELS 6 [A-Za-z ]+?rotation) *\n/, '$1 Xscale Yscale Zscale\n').replace('CHANNELS 6', 'CHANNELS 9');
    const [counts, ...frames] = motion.split('\n');
    const withScale = (value) => frames.map((l, f) => {
      if (!l.trim() || /^Frame Time/.test(l)) return l;
      const v = l.trim().split(/\s+/);
      return [...v.slice(0, 6), f === 10 ? value : '1', '1', '1', ...v.slice(6)].join(' ');
    });
    const ok = load(bytesOf(`${scaledHead}MOTION\n${[counts, ...withScale('1')].join('\n')}`), 'scaled.bvh');
    expect(ok.ok, ok.error).toBe(true);
    expect(maxDiff(ok.local, intact.local)).toBe(0);
    expect(ok.info.notes.some((n) => /^scale channels skipped \(1 on every frame\): (root|joint) 'Hips' Xscale, (root|joint) 'Hips' Yscale, (root|joint) 'Hips' Zscale$/.test(n)), ok.info.notes.join('\n')).toBe(true);
    const bad = load(bytesOf(`${scaledHead}MOTION\n${[counts, ...withScale('2')].join('\n')}`), 'scaled2.bvh');
    expect(bad.ok).toBe(false);
    expect(bad.error).toMatch(/line \d+: frame \d+: joint 'Hips' is scaled by 2 \(scale channels other than 1 are not supported\)/);
  });

  it('NaN, an unknown rotation keyword and a truncated clip are refused with the line', () => {
    const nan = lf.replace(/(Frame Time: [^\n]+\n)(\S+)/, '$1nan');
    expect(load(bytesOf(nan), 'nan.bvh').error).toMatch(/line \d+: frame 0, value 1: 'nan' is not a finite number/);
    const w = lf.replace('Xrotation', 'Wrotation');
    expect(load(bytesOf(w), 'w.bvh').error).toMatch(/line \d+: CHANNELS of .*: unknown channel 'Wrotation'/);
    const cut = lf.split('\n').slice(0, -20).join('\n');
    expect(load(bytesOf(cut), 'cut.bvh').error).toMatch(/line \d+: file ends after \d+ of the 344 frames/);
  });
});

describe.skipIf(!has(RIGGED))('glTF: RiggedSimple with defects', () => {
  const json = has(RIGGED) ? JSON.parse(textOf(RIGGED)) : {};
  const mutated = (edit) => {
    const j = structuredClone(json);
    edit(j);
    return bytesOf(JSON.stringify(j));
  };
  let intact;
  beforeAll(() => {
    intact = load(bytesOf(JSON.stringify(json)), 'intact.gltf');
    expect(intact.ok).toBe(true);
    expect(intact.meshes[0].normals?.length).toBeGreaterThan(0);
  });
  const prim = (j) => j.meshes[0].primitives[0];

  it.each([
    ['an unknown attribute', (j) => { prim(j).attributes.FOO_BAR = 2; }, /^1 unknown vertex attribute\(s\) skipped$/, true],
    ['NORMAL naming an accessor that does not exist', (j) => { prim(j).attributes.NORMAL = 99; },
      /^1 normal\/UV set\(s\) dropped: face corners refer to values the file does not have$/, false],
    ['a missing material', (j) => { prim(j).material = 7; }, /^1 primitive\(s\) name a material the file does not have/, true],
  ])('%s: loads with a note, positions and skin as the intact file', (_, edit, note, keepsNormals) => {
    const a = load(mutated(edit), 'm.gltf');
    expect(a.ok, a.error).toBe(true);
    expect(a.info.notes.some((n) => note.test(n)), a.info.notes.join('\n')).toBe(true);
    expect(maxDiff(a.meshes[0].positions, intact.meshes[0].positions)).toBe(0);
    expect(maxDiff(a.meshes[0].skinWeights, intact.meshes[0].skinWeights)).toBe(0);
    expect(maxDiff(a.local, intact.local)).toBe(0);
    expect((a.meshes[0].normals?.length ?? 0) > 0).toBe(keepsNormals);
  });

  it('a bad POSITION accessor, NaN positions and a truncated buffer are refused, naming the element', () => {
    expect(load(mutated((j) => { prim(j).attributes.POSITION = 99; }), 'p.gltf').error).toMatch(/POSITION: accessor 99 does not exist/);
    const bin = Buffer.from(json.buffers[0].uri.split(',')[1], 'base64');
    const pos = json.accessors[prim(json).attributes.POSITION];
    const at = (json.bufferViews[pos.bufferView].byteOffset ?? 0) + (pos.byteOffset ?? 0);
    const nan = Buffer.from(bin);
    nan.writeFloatLE(NaN, at + 4);
    const n = load(mutated((j) => { j.buffers[0].uri = `data:application/octet-stream;base64,${nan.toString('base64')}`; }), 'nan.gltf');
    expect(n.ok).toBe(false);
    expect(n.error).toMatch(/not finite|NaN/i);
    const cut = load(mutated((j) => {
      j.buffers[0].uri = `data:application/octet-stream;base64,${bin.subarray(0, 6000).toString('base64')}`;
      j.buffers[0].byteLength = 6000;
    }), 'cut.gltf');
    expect(cut.ok).toBe(false);
    expect(cut.error).toMatch(/buffer|bufferView|beyond|short/i);
  });
});

describe.skipIf(!has(CUBE))('FBX: the Maya blend-shape cube (ASCII 7700) with bad indices', () => {
  const file = CUBE;
  const fbx = textOf(file);
  let intact;
  beforeAll(() => {
    intact = load(bytesOf(fbx), 'cube.fbx');
    expect(intact.ok).toBe(true);
    expect(intact.meshes[0].uvs?.length).toBeGreaterThan(0);
  });

  it('a UV index past the UVs drops the UVs with a note; the geometry is the intact file\'s', () => {
    const bad = fbx.replace(/(UVIndex: \*24 \{\s*a: )0,1,/, '$10,99,');
    expect(bad).not.toBe(fbx);
    const a = load(bytesOf(bad), 'uv.fbx');
    expect(a.ok, a.error).toBe(true);
    expect(a.info.notes).toContain('1 normal/UV set(s) dropped: face corners refer to values the file does not have');
    expect(a.meshes[0].uvs?.length ?? 0).toBe(0);
    // Without UVs, corners split only by normals: the same triangles over the same points.
    const points = (m) => {
      const out = [];
      for (const i of m.indices) out.push(...m.positions.subarray(3 * i, 3 * i + 3));
      return out;
    };
    expect(maxDiff(points(a.meshes[0]), points(intact.meshes[0]))).toBeLessThan(1e-6);
  });

  it('a vertex index past the vertices is refused', () => {
    // ufbx itself fails on it (with bad indices as errors or as NO_INDEX alike), without naming the
    // index; the mesh reader's own check ("face corner N refers to a vertex ...") guards the rest.
    const bad = fbx.replace(/(PolygonVertexIndex: \*24 \{\s*a: )0,1,/, '$10,99,');
    expect(bad).not.toBe(fbx);
    const a = load(bytesOf(bad), 'v.fbx');
    expect(a.ok).toBe(false);
    expect(a.error).toBe("v.fbx: FBX: Failed to load (the file's structure is corrupt or truncated)");
  });
});
