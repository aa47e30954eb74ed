// OBJ import and export through the WASM JS API: index forms, triangulation, groups, UVs and
// normals, units, the MakeHuman base mesh and its targets, exact round trips and bad input.
import { readdirSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { dataPath, hasData, readData } from './data.mjs';

let core;
beforeAll(async () => {
  core = await loadCore();
});

const encode = (text) => new TextEncoder().encode(text);
const decode = (bytes) => new TextDecoder().decode(bytes);

function loadOk(text, name = 'test.obj', options) {
  const r = core.loadAsset(typeof text === 'string' ? encode(text) : text, name, options);
  if (!r.ok) throw new Error(r.error);
  return r.asset;
}
function loadError(text, name = 'bad.obj') {
  const r = core.loadAsset(encode(text), name);
  expect(r.ok, 'should be refused').toBe(false);
  expect(core.broken).toBe(false);
  return r.error;
}
const triangles = (indices) => Array.from({ length: indices.length / 3 }, (_, i) => Array.from(indices.slice(3 * i, 3 * i + 3)));

// Signed area of 2D triangles / polygons in the XY plane (counter-clockwise positive).
const triangleArea = (p, [a, b, c]) => ((p[3 * b] - p[3 * a]) * (p[3 * c + 1] - p[3 * a + 1]) - (p[3 * c] - p[3 * a]) * (p[3 * b + 1] - p[3 * a + 1])) / 2;
const polygonArea = (xy) => xy.reduce((s, [x, y], i) => s + (x * xy[(i + 1) % xy.length][1] - xy[(i + 1) % xy.length][0] * y) / 2, 0);

describe('OBJ faces', () => {
  const quad = 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n';

  it('reads every index form and negative indices to the same mesh', () => {
    const forms = [
      ['f 1 2 3 4', false, false],
      ['f 1/1 2/2 3/3 4/4', true, false],
      ['f 1//1 2//1 3//1 4//1', false, true],
      ['f 1/1/1 2/2/1 3/3/1 4/4/1', true, true],
      ['f -4/-4/-1 -3/-3/-1 -2/-2/-1 -1/-1/-1', true, true],
    ];
    for (const [form, uv, normal] of forms) {
      const m = loadOk(quad + form).mesh(0);
      expect(Array.from(m.positions)).toEqual([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0]);
      expect(triangles(m.indices)).toEqual([
        [0, 1, 2],
        [0, 2, 3],
      ]);
      expect(m.uvs !== undefined, form).toBe(uv);
      expect(m.normals !== undefined, form).toBe(normal);
    }
  });

  it('keeps UVs and normals that map one to one, flipping v to glTF', () => {
    const a = loadOk(quad + 'f 1/1/1 2/2/1 3/3/1 4/4/1');
    const m = a.mesh(0);
    expect(Array.from(m.uvs)).toEqual([0, 1, 1, 1, 1, 0, 0, 0]);
    expect(Array.from(m.normals)).toEqual([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1]);
    expect(a.info.notes.join('\n')).toMatch(/v flipped/);
  });

  it('drops UVs that do not map one to one (seams) with a note, and never splits vertices', () => {
    const a = loadOk(quad + 'vt 0.5 0.5\nf 1/1 2/2 3/3\nf 1/5 3/3 4/4');
    expect(a.mesh(0).uvs).toBeUndefined();
    expect(a.mesh(0).positions.length).toBe(12);
    expect(a.info.notes.join('\n')).toMatch(/UVs dropped on 1 of 1 meshes \(first 'default': 1 face corners disagree/);
    const b = loadOk(quad + 'f 1/1 2/2 3/3\nf 1 3 4');
    expect(b.mesh(0).uvs).toBeUndefined();
    expect(b.info.notes.join('\n')).toMatch(/some face corners have none/);
    // Two indices of the same value are not a seam.
    expect(loadOk(quad + 'vt 0 0\nf 1/1 2/2 3/3\nf 1/5 3/3 4/4').mesh(0).uvs).toBeDefined();
  });

  it('splits every quad from its first vertex, convex or not, so that morphs triangulate alike', () => {
    const dart = [[0, 0], [2, 1], [4, 0], [2, 3]]; // reflex at vertex 1
    const a = loadOk(dart.map(([x, y]) => `v ${x} ${y} 0`).join('\n') + '\nf 1 2 3 4\n');
    expect(triangles(a.mesh(0).indices)).toEqual([
      [0, 1, 2],
      [0, 2, 3],
    ]);
    expect(a.info.notes.join('\n')).toMatch(/1 non-convex quads split from their first vertex/);
  });

  it('fans convex polygons from their first vertex, and ear-clips non-convex ones into the same area', () => {
    const hexagon = [[2, 0], [3, 1], [3, 2], [2, 3], [1, 2], [1, 1]];
    const shapes = {
      hexagon,
      arrow: [[0, 0], [2, 1], [4, 0], [3, 2], [2, 3]],
      L: [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]],
      comb: [[0, 0], [5, 0], [5, 3], [4, 1], [3, 3], [2, 1], [1, 3], [0, 1]],
      star: Array.from({ length: 10 }, (_, i) => [Math.cos((i * Math.PI) / 5) * (i % 2 ? 1 : 2.5), Math.sin((i * Math.PI) / 5) * (i % 2 ? 1 : 2.5)]),
    };
    for (const [name, xy] of Object.entries(shapes)) {
      for (const rotated of [0, 1, 2]) {
        const pts = [...xy.slice(rotated), ...xy.slice(0, rotated)];
        const text = pts.map(([x, y]) => `v ${x} ${y} 0`).join('\n') + `\nf ${pts.map((_, i) => i + 1).join(' ')}\n`;
        const a = loadOk(text);
        const m = a.mesh(0);
        const tris = triangles(m.indices);
        expect(tris.length, name).toBe(pts.length - 2);
        const areas = tris.map((t) => triangleArea(m.positions, t));
        areas.forEach((s) => expect(s, `${name} triangle orientation`).toBeGreaterThan(0));
        expect(areas.reduce((s, x) => s + x, 0)).toBeCloseTo(polygonArea(pts), 5);
        if (name === 'hexagon') expect(tris[0][0]).toBe(0); // fan
        expect(a.info.notes.some((n) => n.includes('ear clipping'))).toBe(name !== 'hexagon');
        a.dispose();
      }
    }
  });

  it('keeps the winding of clockwise and non-planar polygons', () => {
    const cw = loadOk('v 0 0 0\nv 0 1 0\nv 1 1 0\nv 1 0 0\nf 1 2 3 4\n').mesh(0);
    triangles(cw.indices).forEach((t) => expect(triangleArea(cw.positions, t)).toBeLessThan(0));
    const bent = loadOk('v 0 0 0\nv 1 0 0.2\nv 1 1 0\nv 0 1 0.2\nf 1 2 3 4\n').mesh(0);
    expect(triangles(bent.indices)).toEqual([
      [0, 1, 2],
      [0, 2, 3],
    ]);
  });
});

describe('OBJ groups, line endings, units', () => {
  it('makes one mesh per group name with its own vertices in file order', () => {
    const text = ['v 0 0 0', 'v 1 0 0', 'v 0 1 0', 'v 5 5 5', 'v 1 1 0', 'v 2 2 2',
      'f 1 2 3', 'o second', 'f 6 4 5', 'g first part', 'f 2 5 3', 'o second', 'f -1 -3 -2', 'g', 'f 1 3 2'].join('\n');
    const a = loadOk(text);
    expect(a.info.meshes.map((m) => m.name)).toEqual(['default', 'second', 'first part']);
    const second = a.mesh(1);
    expect(Array.from(second.positions)).toEqual([5, 5, 5, 1, 1, 0, 2, 2, 2]); // file order: v4, v5, v6
    expect(triangles(second.indices)).toEqual([[2, 0, 1], [2, 0, 1]]);
    expect(triangles(a.mesh(0).indices)).toEqual([[0, 1, 2], [0, 2, 1]]); // "g" alone is the default group again
    expect(Array.from(a.mesh(2).positions)).toEqual([1, 0, 0, 0, 1, 0, 1, 1, 0]);
    expect(triangles(a.mesh(2).indices)).toEqual([[0, 2, 1]]);
  });

  it('ignores comments, materials and smoothing; reads CRLF, CR, tabs; notes other statements', () => {
    const lines = ['# a comment', 'mtllib x.mtl', 'o thing', 'v\t0 0 0', 'v 1 0 0  ', 'v 0 1 0 1.0', 'usemtl skin', 's off', 'l 1 2', 'f 1 2 3', ''];
    const a = loadOk(lines.map((l, i) => l + ['\r\n', '\r', '\n'][i % 3]).join(''));
    expect(a.info.meshes).toEqual([{ name: 'thing', vertices: 3, triangles: 1, skinned: false, morphTargets: 0 }]);
    expect(a.info.notes.join('\n')).toMatch(/ignored OBJ statements: l/);
  });

  it('keeps numbers as metres with a note on the likely unit, or applies a given unit scale', () => {
    const cm = 'v 0 0 0\nv 40 0 0\nv 0 170 0\nf 1 2 3\n';
    const a = loadOk(cm);
    expect(a.info.unitScale).toBe(1);
    expect(Array.from(a.mesh(0).positions)).toEqual([0, 0, 0, 40, 0, 0, 0, 170, 0]);
    expect(a.info.notes.join('\n')).toMatch(/OBJ has none.*height 170.*suggests centimetres/);
    const b = loadOk(cm, 'cm.obj', { unitScale: 0.01 });
    expect(b.info.unitScale).toBeCloseTo(0.01, 8);
    expect(b.mesh(0).positions[7]).toBeCloseTo(1.7, 6);
    expect(b.info.notes.join('\n')).toMatch(/as given/);
    expect(loadOk('v 0 0 0\nv 1 0 0\nv 0 1.8 0\nf 1 2 3\n').info.notes.join('\n')).not.toMatch(/suggests/);
  });
});

// Group names in order of their first face, and each group's distinct vertices and faces, read from
// the file text as the importer's expectation.
function objFacts(text) {
  const groups = new Map();
  let current = 'default';
  for (const line of text.split(/\r\n|\r|\n/)) {
    const [key, ...rest] = line.trim().split(/\s+/);
    if (key === 'g' || key === 'o') current = rest.join(' ') || 'default';
    if (key !== 'f') continue;
    if (!groups.has(current)) groups.set(current, { vertices: new Set(), faces: 0, corners: 0 });
    const g = groups.get(current);
    g.faces += 1;
    g.corners += rest.length;
    rest.forEach((c) => g.vertices.add(Number(c.split('/')[0])));
  }
  return groups;
}

describe.skipIf(!hasData)('OBJ on the MakeHuman base mesh', () => {
  const file = 'meshes/makehuman_base.obj';

  it('gives one mesh per group with the file counts, the 13,380-vertex body, and a decimetre note', () => {
    const bytes = readData(file);
    const facts = objFacts(decode(bytes));
    const a = loadOk(bytes, file);
    expect(a.info.format).toBe('obj');
    expect(a.info.meshes.map((m) => m.name)).toEqual([...facts.keys()]);
    for (const m of a.info.meshes) {
      const g = facts.get(m.name);
      expect(m.vertices, m.name).toBe(g.vertices.size);
      expect(m.triangles, m.name).toBe(g.corners - 2 * g.faces); // n-2 triangles per n-gon
    }
    expect(a.info.meshes[0]).toMatchObject({ name: 'body', vertices: 13380 });
    expect(a.info.meshes.filter((m) => m.name.startsWith('joint-')).length).toBeGreaterThan(100);
    const notes = a.info.notes.join('\n');
    expect(notes).toMatch(/suggests decimetres/);
    expect(notes).toMatch(/UVs dropped/);
    const body = a.mesh(0);
    expect(body.positions.every(Number.isFinite)).toBe(true);
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = 1; i < body.positions.length; i += 3) (lo = Math.min(lo, body.positions[i])), (hi = Math.max(hi, body.positions[i]));
    expect(hi - lo).toBeGreaterThan(15); // decimetres, kept as they are
    const metres = loadOk(bytes, file, { unitScale: 0.1 }).mesh(0);
    expect(metres.positions[1]).toBeCloseTo(body.positions[1] * 0.1, 5);
    a.dispose();
  });

  it('a target applied to the base gives a mesh of identical topology', () => {
    const base = decode(readData(file));
    const dir = dataPath('meshes/makehuman_targets');
    for (const target of readdirSync(dir).filter((f) => f.endsWith('.target'))) {
      const offsets = new Map();
      for (const line of decode(readData(`meshes/makehuman_targets/${target}`)).split(/\r?\n/)) {
        const t = line.trim().split(/\s+/);
        if (t.length === 4 && !line.startsWith('#')) offsets.set(Number(t[0]), t.slice(1).map(Number));
      }
      let v = 0;
      const morphed = base
        .split('\n')
        .map((line) => {
          if (!line.startsWith('v ')) return line;
          const d = offsets.get(v++);
          if (!d) return line;
          const p = line.trim().split(/\s+/).slice(1).map(Number);
          return `v ${p[0] + d[0]} ${p[1] + d[1]} ${p[2] + d[2]}`;
        })
        .join('\n');
      const a = loadOk(base, 'base.obj');
      const b = loadOk(morphed, 'morphed.obj');
      expect(b.info.meshes).toEqual(a.info.meshes);
      const ma = a.mesh(0);
      const mb = b.mesh(0);
      expect(mb.indices).toEqual(ma.indices);
      let moved = 0;
      for (let i = 0; i < ma.positions.length; i += 3) if (ma.positions[i + 1] !== mb.positions[i + 1] || ma.positions[i] !== mb.positions[i]) moved += 1;
      expect(moved, target).toBeGreaterThan(0);
      a.dispose();
      b.dispose();
    }
  });

  it('exports every mesh and re-imports it exactly (positions, indices, names)', () => {
    const a = loadOk(readData(file), file);
    const out = a.export('obj');
    expect(out.ok).toBe(true);
    const b = loadOk(out.bytes, 'again.obj');
    expect(b.info.meshes).toEqual(a.info.meshes);
    for (let i = 0; i < a.info.meshes.length; ++i) {
      expect(b.mesh(i).positions).toEqual(a.mesh(i).positions);
      expect(b.mesh(i).indices).toEqual(a.mesh(i).indices);
    }
    a.dispose();
    b.dispose();
  });
});

describe('OBJ export', () => {
  it('round-trips generated meshes exactly, UVs and normals included', () => {
    let text = 'o grid\n';
    const n = 7;
    for (let i = 0; i < n; ++i) for (let j = 0; j < n; ++j) text += `v ${Math.sin(i * 1.3) * 0.123456789} ${j / 3} ${Math.cos(i + j) * 1e-3}\n`;
    for (let i = 0; i < n; ++i) for (let j = 0; j < n; ++j) text += `vt ${i / 7} ${j / 9}\n`;
    for (let i = 0; i < n; ++i) for (let j = 0; j < n; ++j) text += `vn 0 ${Math.sin(i)} ${Math.cos(j)}\n`;
    for (let i = 0; i + 1 < n; ++i)
      for (let j = 0; j + 1 < n; ++j) {
        const k = i * n + j + 1;
        text += `f ${[k, k + n, k + n + 1, k + 1].map((x) => `${x}/${x}/${x}`).join(' ')}\n`;
      }
    text += 'o plain\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n';
    const a = loadOk(text);
    const b = loadOk(a.export('obj').bytes, 'again.obj');
    expect(b.info.meshes).toEqual(a.info.meshes);
    for (const i of [0, 1]) {
      for (const key of ['positions', 'indices', 'uvs', 'normals']) expect(b.mesh(i)[key], key).toEqual(a.mesh(i)[key]);
    }
    expect(a.mesh(0).uvs).toBeDefined();
    expect(a.mesh(1).uvs).toBeUndefined();
  });

  it('refuses an asset without a mesh', async () => {
    const bvh = 'HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 1\nFrame Time: 1\n\n';
    const r = loadOk(bvh, 'a.bvh').export('obj');
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(/no mesh/);
  });
});

describe('OBJ read leniently: references to attributes the file lacks', () => {
  // A skinned cylinder like a published data set's: rings of 8 vertices, faces written "a/a b/b c/c"
  // although the file has no vt (nor vn) lines. Blender, three.js and tinyobjloader load the geometry.
  const rings = 5, around = 8;
  let text = '# cylinder without vt lines\n';
  for (let r = 0; r < rings; r++)
    for (let k = 0; k < around; k++) text += `v ${Math.cos((2 * Math.PI * k) / around)} ${r * 0.5} ${Math.sin((2 * Math.PI * k) / around)}\n`;
  const faces = [];
  for (let r = 0; r + 1 < rings; r++)
    for (let k = 0; k < around; k++) {
      const a = r * around + k + 1, b = r * around + ((k + 1) % around) + 1;
      faces.push([a, b, b + around], [a, b + around, a + around]);
    }
  const cylinder = text + faces.map((f) => `f ${f.map((i) => `${i}/${i}`).join(' ')}`).join('\n') + '\n';

  it('loads the geometry of faces citing texture coordinates the file lacks, with a note', () => {
    const a = loadOk(cylinder, 'cylinder.obj');
    const m = a.mesh(0);
    expect(m.positions.length / 3).toBe(rings * around);
    expect(triangles(m.indices)).toEqual(faces.map((f) => f.map((i) => i - 1)));
    expect(m.uvs).toBeUndefined();
    expect(a.info.notes.join('\n')).toMatch(new RegExp(`^${faces.length * 3} face corners refer to texture coordinates the file does not have \\(first: line 42 uses 1, the file has 0\\)`, 'm'));
  });

  it('drops missing normals and UVs by reference, keeping the ones that exist', () => {
    const tri = 'v 0 0 0\nv 1 0 0\nv 0 1 0\n';
    const a = loadOk(tri + 'f 1//1 2//1 3//1\n');
    expect(a.mesh(0).normals).toBeUndefined();
    expect(a.info.notes.join('\n')).toMatch(/3 face corners refer to normals the file does not have \(first: line 4 uses 1, the file has 0\)/);
    const b = loadOk(tri + 'vt 0 0\nf 1/1 2/2 3/1\n');
    expect(b.info.notes.join('\n')).toMatch(/1 face corners refer to texture coordinates .*line 5 uses 2, the file has 1/);
    expect(b.info.notes.join('\n')).toMatch(/UVs dropped on 1 of 1 meshes .*some face corners have none/);
    const c = loadOk(tri + 'f -1/-1/-1 -2/-2/-2 -3/-3/-3\n');
    expect(triangles(c.mesh(0).indices)).toEqual([[2, 1, 0]]);
    expect(c.info.notes.join('\n')).toMatch(/3 face corners refer to normals .*one before the first, the file has 0/);
  });

  it('still refuses a vertex index past the vertices (wrong geometry)', () => {
    const broken = cylinder.replace('f 1/1 2/2 10/10', 'f 1/1 2/2 41/41');
    expect(broken).not.toBe(cylinder);
    expect(loadError(broken, 'bad.obj')).toBe('bad.obj: line 42: face uses vertex 41 but the file has 40');
  });
});

describe('OBJ bad input: clear errors with line numbers, no abort', () => {
  const tri = 'v 0 0 0\nv 1 0 0\nv 0 1 0\n';
  it('out-of-range, zero and backward indices', () => {
    expect(loadError(tri + 'f 1 2 4\n')).toBe('bad.obj: line 4: face uses vertex 4 but the file has 3');
    expect(loadError(tri + 'f 1 2 3\nf 1 2 0\n')).toMatch(/line 5: face: '0' is not a valid vertex index/);
    expect(loadError(tri + 'f -1 -2 -4\n')).toMatch(/line 4: face: vertex index -4 reaches before the first vertex/);
    expect(loadError(tri + 'f 1 2 99999999999\n')).toMatch(/line 4: .*out of range/);
  });

  it('NaN, infinite and malformed numbers', () => {
    for (const bad of ['nan', 'inf', '1e999', 'x', '1,5']) expect(loadError(`v 0 0 0\nv 1 ${bad} 0\nv 0 1 0\nf 1 2 3\n`)).toMatch(/line 2: vertex: '.*' is not a finite number/);
    expect(loadError(tri + 'vn 0 nan 1\n')).toMatch(/line 4: normal: 'nan' is not a finite number/);
    expect(loadError(tri + 'vt 0.5 -inf\n')).toMatch(/line 4: texture coordinate: '-inf' is not a finite number/);
  });

  it('malformed statements', () => {
    expect(loadError('v 1 2\n')).toMatch(/line 1: vertex needs at least 3 numbers, has 2/);
    expect(loadError(tri + 'f 1 2\n')).toMatch(/line 4: face has 2 vertices, needs at least 3/);
    expect(loadError(tri + 'f 1/2/3/4 2 3\n')).toMatch(/line 4: face: .* is not a valid/);
    expect(loadError(tri + 'f a b c\n')).toMatch(/line 4: face: 'a' is not a valid vertex index/);
    expect(loadError(tri + 'f 1.5 2 3\n')).toMatch(/line 4: face: '1.5' is not a valid vertex index/);
    expect(loadError(tri + 'vn 1 2 3 4\n')).toMatch(/line 4: normal has more than 3 numbers/);
    expect(loadError('\u0000\u0001garbage\n')).toMatch(/line 1: not an OBJ statement: '\\x00\\x01garbage'/);
  });

  it('empty files and files without vertices', () => {
    expect(loadError('')).toMatch(/empty/);
    expect(loadError('# only a comment\r\n\r\n')).toMatch(/no vertices/);
  });
});
