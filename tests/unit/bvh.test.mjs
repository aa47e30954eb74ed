// BVH import and export through the WASM JS API: hand-computed forward kinematics, every channel
// order, unit detection, the real CMU files, BVH -> BVH round trips and bad input.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { bvhFiles, gltfFiles, hasData, readData } from './data.mjs';

let core;
beforeAll(async () => {
  core = await loadCore();
});

const encode = (text) => new TextEncoder().encode(text);
const decode = (bytes) => new TextDecoder().decode(bytes);

function load(text, name = 'test.bvh', options) {
  return core.loadAsset(typeof text === 'string' ? encode(text) : text, name, options);
}
function loadOk(text, name, options) {
  const r = load(text, name, options);
  if (!r.ok) throw new Error(r.error);
  return r.asset;
}
function loadError(text, name = 'bad.bvh') {
  const r = load(text, name);
  expect(r.ok, 'should be refused').toBe(false);
  expect(core.broken).toBe(false);
  return r.error;
}

// Model-space position of joint j on frame f, from modelPositions().
const positionOf = (asset, f, j) => {
  const p = asset.modelPositions(0);
  const n = asset.info.jointNames.length;
  return Array.from(p.slice((f * n + j) * 3, (f * n + j) * 3 + 3));
};

function expectClose(actual, expected, tolerance = 1e-5) {
  expect(actual.length).toBe(expected.length);
  actual.forEach((a, i) => expect(Math.abs(a - expected[i]), `component ${i}: ${a} vs ${expected[i]}`).toBeLessThan(tolerance));
}

// Independent oracle for rotations: 3x3 matrices, row-major arrays of rows.
const deg = Math.PI / 180;
const rot = {
  X: (a) => [[1, 0, 0], [0, Math.cos(a * deg), -Math.sin(a * deg)], [0, Math.sin(a * deg), Math.cos(a * deg)]],
  Y: (a) => [[Math.cos(a * deg), 0, Math.sin(a * deg)], [0, 1, 0], [-Math.sin(a * deg), 0, Math.cos(a * deg)]],
  Z: (a) => [[Math.cos(a * deg), -Math.sin(a * deg), 0], [Math.sin(a * deg), Math.cos(a * deg), 0], [0, 0, 1]],
};
const mul = (a, b) => a.map((row) => [0, 1, 2].map((c) => row[0] * b[0][c] + row[1] * b[1][c] + row[2] * b[2][c]));
const apply = (m, v) => m.map((row) => row[0] * v[0] + row[1] * v[1] + row[2] * v[2]);

// A three-joint chain: root with positions, a spine, a head with an End Site.
const chain = (motion) => `HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 1 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Head
    {
      OFFSET 0 1 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 0 0.5 0
      }
    }
  }
}
MOTION
Frames: ${motion.length}
Frame Time: 0.04
${motion.join('\n')}
`;

describe('BVH forward kinematics on a hand-written file', () => {
  it('gives the hand-computed world positions', () => {
    // Frame 1: root at (1,2,3) turned 90 deg about Z (+Y -> -X); spine bent 90 deg about X (+Y -> +Z).
    const a = loadOk(chain(['0 0 0 0 0 0 0 0 0 0 0 0', '1 2 3 90 0 0 0 90 0 0 0 0']), 'chain.bvh', { unitScale: 1 });
    expect(a.info.jointNames).toEqual(['Hips', 'Spine', 'Head', 'Head_end']);
    expect(a.info.parents).toEqual([-1, 0, 1, 2]);
    expect(a.info.clips[0].frames).toBe(2);
    expect(a.info.clips[0].fps).toBeCloseTo(25, 5);
    expectClose(positionOf(a, 0, 3), [0, 2.5, 0]);
    expectClose(positionOf(a, 1, 0), [1, 2, 3]);
    expectClose(positionOf(a, 1, 1), [0, 2, 3]);
    expectClose(positionOf(a, 1, 2), [0, 2, 4]);
    expectClose(positionOf(a, 1, 3), [0, 2, 4.5]);
    // The rest pose is the OFFSETs without rotation.
    const rest = a.restLocal();
    expectClose(Array.from(rest.slice(10, 20)), [0, 1, 0, 0, 0, 0, 1, 1, 1, 1]);
    a.dispose();
  });

  it('multiplies rotation channels in the listed order, for all six orders', () => {
    const angles = [30, -50, 70];
    for (const order of ['XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX']) {
      const text = `HIERARCHY
ROOT root
{
\tOFFSET 0 0 0
\tCHANNELS 3 ${[...order].map((c) => `${c}rotation`).join(' ')}
\tEnd Site
\t{
\t\tOFFSET 0.3 0.5 -0.2
\t}
}
MOTION
Frames: 1
Frame Time: 0.0333333
${angles.join(' ')}
`;
      const a = loadOk(text, `${order}.bvh`, { unitScale: 1 });
      const m = mul(mul(rot[order[0]](angles[0]), rot[order[1]](angles[1])), rot[order[2]](angles[2]));
      expectClose(positionOf(a, 0, 1), apply(m, [0.3, 0.5, -0.2]), 1e-6);
      expect(a.info.clips[0].fps).toBe(30);
      a.dispose();
    }
  });

  it('adds position channels to the OFFSET on any joint, with any subset of channels', () => {
    const text = `HIERARCHY
ROOT root
{
  OFFSET 0 1 0
  CHANNELS 1 Yposition
  JOINT slider
  {
    OFFSET 1 0 0
    CHANNELS 2 Zposition Yrotation
    End Site
    {
      OFFSET 1 0 0
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.1
0.5 2 90
`;
    const a = loadOk(text, 'subset.bvh', { unitScale: 1 });
    expectClose(positionOf(a, 0, 0), [0, 1.5, 0]);
    expectClose(positionOf(a, 0, 1), [1, 1.5, 2]);
    expectClose(positionOf(a, 0, 2), [1, 1.5, 1]); // +X turned 90 deg about Y is -Z
    a.dispose();
  });

  it('reads several ROOTs, names on the brace line, CR / CRLF / LF line endings and tabs', () => {
    const text = [
      'HIERARCHY',
      'ROOT a {',
      '\tOFFSET 0 0 0',
      '\tCHANNELS 3 Xposition Yposition Zposition',
      '}',
      'ROOT b',
      '{',
      '\tOFFSET\t1\t0\t0',
      '\tCHANNELS 1 Xrotation',
      '\tJOINT b1',
      '\t{',
      '\t\tOFFSET 0 0 0',
      '\t\tCHANNELS 0',
      '\t}',
      '}',
      'MOTION',
      'Frames:\t2',
      'Frame Time:\t0.5',
      '1 2 3 45',
      '4 5 6 90',
      '',
    ];
    const eols = ['\r\n', '\r', '\n'];
    const a = loadOk(text.map((l, i) => l + eols[i % 3]).join(''), 'roots.bvh', { unitScale: 1 });
    expect(a.info.jointNames).toEqual(['a', 'b', 'b1']);
    expect(a.info.parents).toEqual([-1, -1, 1]);
    expect(a.info.clips[0].fps).toBe(2);
    expectClose(positionOf(a, 1, 0), [4, 5, 6]);
    expectClose(positionOf(a, 1, 2), [1, 0, 0]); // zero-length offset: on its parent
    a.dispose();
  });
});

describe('BVH unit detection', () => {
  // A 1.5 m stick figure (head end to toe) in the given unit.
  const figure = (unit) => `HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftUpLeg
  {
    OFFSET ${0.1 / unit} 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 ${-0.85 / unit} 0
    }
  }
  JOINT Head
  {
    OFFSET 0 ${0.55 / unit} 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 ${0.1 / unit} 0
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.0083333
${0.2 / unit} ${0.9 / unit} ${0.3 / unit} 10 20 30 -40 10 5 15 0 0
`;
  const units = [
    ['metres', 1],
    ['decimetres', 0.1],
    ['CMU units', 0.056444],
    ['inches', 0.0254],
    ['centimetres', 0.01],
    ['millimetres', 0.001],
  ];

  it('detects each candidate unit from the rest height and converts to metres', () => {
    const reference = loadOk(figure(1), 'm.bvh');
    for (const [name, scale] of units) {
      const a = loadOk(figure(scale), `${name}.bvh`);
      expect(a.info.unitScale).toBeCloseTo(scale, 6);
      expect(a.info.figureHeight).toBeCloseTo(1.5, 4);
      expect(a.info.notes.join('\n')).toContain(`units: ${name} (`);
      expect(a.info.notes.join('\n')).toMatch(/detected from figure height \d/);
      expectClose(a.modelPositions(0), reference.modelPositions(0), 1e-5);
      a.dispose();
    }
    reference.dispose();
  });

  it('keeps any plausible figure in metres, from a 0.5 m doll to a 4 m giant', () => {
    for (const metres of [0.5, 1.0, 2.2, 4.0]) {
      const a = loadOk(figure(1.5 / metres), 'sized.bvh');
      expect(a.info.unitScale).toBe(1);
      expect(a.info.figureHeight).toBeCloseTo(metres, 4);
      a.dispose();
    }
  });

  it('takes a given unit scale and says so', () => {
    const a = loadOk(figure(0.01), 'given.bvh', { unitScale: 0.02 });
    expect(a.info.unitScale).toBeCloseTo(0.02, 7);
    expect(a.info.figureHeight).toBeCloseTo(3.0, 4);
    expect(a.info.notes.join('\n')).toContain('as given');
    a.dispose();
    const r = core.loadAsset(encode(figure(1)), 'neg.bvh', { unitScale: -1 });
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(/unit scale/);
  });

  it('says that BVH axes are kept (Y-up, right-handed, like glTF)', () => {
    const a = loadOk(figure(1), 'axes.bvh');
    expect(a.info.notes.join('\n')).toMatch(/Y-up.*right-handed/);
    a.dispose();
  });
});

// Counts from the file text itself, as the expectations for the importer.
function fileFacts(text) {
  const t = text.replace(/\r\n?/g, '\n');
  return {
    joints: (t.match(/^\s*(ROOT|JOINT)\s/gm) ?? []).length + (t.match(/^\s*End Site/gm) ?? []).length,
    endSites: (t.match(/^\s*End Site/gm) ?? []).length,
    frames: Number(t.match(/Frames:\s*(\d+)/)[1]),
    frameTime: Number(t.match(/Frame Time:\s*([\d.]+)/)[1]),
    names: [...t.matchAll(/^\s*(?:ROOT|JOINT)\s+(\S+)/gm)].map((m) => m[1]),
  };
}

describe('BVH on the real CMU files', () => {
  const expectedUnit = (file) => (file.includes('daz') ? ['centimetres', 0.01] : ['CMU units', 0.056444]);

  for (const file of bvhFiles) {
    it.skipIf(!hasData)(`${file}: joints, frames, fps, units and a human figure`, () => {
      const bytes = readData(file);
      const facts = fileFacts(decode(bytes));
      const a = loadOk(bytes, file);
      const { info } = a;
      expect(info.format).toBe('bvh');
      expect(info.jointNames.length).toBe(facts.joints);
      for (const n of facts.names) expect(info.jointNames).toContain(n); // names kept exactly
      expect(info.jointNames.filter((n) => n.endsWith('_end')).length).toBe(facts.endSites);
      expect(info.clips[0].frames).toBe(facts.frames);
      expect(info.clips[0].fps).toBeCloseTo(1 / facts.frameTime, 1);
      expect(info.clips[0].fps).toBe(120);
      const [unitName, scale] = expectedUnit(file);
      expect(info.unitScale).toBeCloseTo(scale, 6);
      expect(info.notes.join('\n')).toContain(`units: ${unitName}`);
      // Joint height (head end to toes) of an adult, and a hip height to match.
      expect(info.figureHeight).toBeGreaterThan(1.3);
      expect(info.figureHeight).toBeLessThan(1.9);
      const hips = info.parents.indexOf(-1);
      const p = a.modelPositions(0);
      expect(p.every(Number.isFinite)).toBe(true);
      expect(a.clipLocal(0).every(Number.isFinite)).toBe(true);
      const n = info.jointNames.length;
      let hipY = 0;
      for (let f = 0; f < facts.frames; ++f) hipY += p[(f * n + hips) * 3 + 1] / facts.frames;
      expect(hipY).toBeGreaterThan(0.5);
      expect(hipY).toBeLessThan(1.2);
      a.dispose();
    });
  }

  it.skipIf(!hasData)('cmu_02_01_walk: 344 frames at 120 fps, walking about 3.4 m along +Z', () => {
    const a = loadOk(readData('mocap/cmu_02_01_walk.bvh'), 'cmu_02_01_walk.bvh');
    expect(a.info.clips[0].frames).toBe(344);
    expect(a.info.clips[0].fps).toBe(120);
    const p = a.modelPositions(0);
    const n = a.info.jointNames.length;
    const dz = p[(343 * n) * 3 + 2] - p[(1 * n) * 3 + 2]; // frame 0 is the added T-pose
    expect(dz).toBeGreaterThan(3.0);
    expect(dz).toBeLessThan(3.8);
    a.dispose();
  });

  it.skipIf(!hasData)('accepts the zero-length offsets of the CMU skeleton (LHipJoint 0 0 0)', () => {
    const a = loadOk(readData('mocap/cmu_02_01_walk.bvh'), 'cmu_02_01_walk.bvh');
    const j = a.info.jointNames.indexOf('LHipJoint');
    expect(j).toBeGreaterThan(0);
    expectClose(Array.from(a.restLocal().slice(j * 10, j * 10 + 3)), [0, 0, 0], 1e-12);
    expectClose(positionOf(a, 5, j), positionOf(a, 5, a.info.parents[j]), 1e-6);
    a.dispose();
  });
});

// World positions of every joint on every frame, by joint name.
function positionsByName(asset) {
  const p = asset.modelPositions(0);
  const names = asset.info.jointNames;
  const out = new Map();
  names.forEach((name, j) => {
    const frames = [];
    for (let f = 0; f < asset.info.clips[0].frames; ++f) frames.push(p.slice((f * names.length + j) * 3, (f * names.length + j) * 3 + 3));
    out.set(name, frames);
  });
  return out;
}

function expectSameMotion(a, b, tolerance) {
  const pa = positionsByName(a);
  const pb = positionsByName(b);
  expect([...pb.keys()].sort()).toEqual([...pa.keys()].sort());
  let worst = 0;
  for (const [name, frames] of pa) frames.forEach((v, f) => v.forEach((x, k) => (worst = Math.max(worst, Math.abs(x - pb.get(name)[f][k])))));
  expect(worst).toBeLessThan(tolerance);
  return worst;
}

describe('BVH export', () => {
  it('re-imports a hand-written file to the same positions, in metres, with End Sites written back', () => {
    const a = loadOk(chain(['0 0 0 0 0 0 0 0 0 0 0 0', '1 2 3 90 0 0 0 90 0 0 0 0', '-1 0.5 2 10 170 -95 33 -20 7 89.9 90 0']), 'c.bvh', {
      unitScale: 0.5,
    });
    const out = a.export('bvh');
    expect(out.ok).toBe(true);
    const text = decode(out.bytes);
    expect(text.match(/End Site/g).length).toBe(1);
    expect(text.match(/CHANNELS 6/g).length).toBe(1); // positions on the root only
    const b = loadOk(out.bytes, 'c2.bvh');
    expect(b.info.unitScale).toBe(1);
    expect(b.info.jointNames).toEqual(a.info.jointNames);
    expect(b.info.parents).toEqual(a.info.parents);
    expect(b.info.clips[0].fps).toBeCloseTo(a.info.clips[0].fps, 4);
    expectSameMotion(a, b, 1e-5);
    a.dispose();
    b.dispose();
  });

  it('writes position channels for non-root joints whose translation is animated', () => {
    const text = chain(['0 0 0 0 0 0 0 0 0 0 0 0']).replace('JOINT Spine\n  {\n    OFFSET 0 1 0\n    CHANNELS 3', 'JOINT Spine\n  {\n    OFFSET 0 1 0\n    CHANNELS 6 Xposition Yposition Zposition');
    const a = loadOk(text.replace(/Frames: 1[\s\S]*$/, 'Frames: 2\nFrame Time: 0.1\n0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0.2 0.3 0 0 0 0 0 0 0\n'), 'p.bvh', { unitScale: 1 });
    const out = decode(a.export('bvh').bytes);
    expect(out.match(/CHANNELS 6/g).length).toBe(2);
    const b = loadOk(encode(out), 'p2.bvh');
    expectSameMotion(a, b, 1e-6);
    a.dispose();
    b.dispose();
  });

  for (const file of bvhFiles) {
    it.skipIf(!hasData)(`${file}: BVH -> BVH keeps world positions within 1e-5 m on every frame`, () => {
      const a = loadOk(readData(file), file);
      const out = a.export('bvh');
      expect(out.ok).toBe(true);
      const b = loadOk(out.bytes, 'again.bvh');
      expect(b.info.unitScale).toBe(1); // our export is in metres and is detected as such
      expect(b.info.jointNames).toEqual(a.info.jointNames);
      expect(b.info.parents).toEqual(a.info.parents);
      expect(b.info.clips[0].frames).toBe(a.info.clips[0].frames);
      expect(b.info.clips[0].fps).toBe(a.info.clips[0].fps);
      expect(decode(out.bytes).match(/End Site/g).length).toBe(fileFacts(decode(readData(file))).endSites);
      expectSameMotion(a, b, 1e-5);
      a.dispose();
      b.dispose();
    });
  }
});

describe('BVH export of glTF skeletons (rest rotations and scale baked in)', () => {
  for (const name of ['walk']) {
    it(`the built-in '${name}' sample re-imports in metres with the same world positions`, () => {
      const r = core.sample(name);
      expect(r.ok, r.error).toBe(true);
      const out = r.asset.export('bvh');
      expect(out.ok, out.error).toBe(true);
      const b = loadOk(out.bytes, `${name}.bvh`); // units detected, not given
      expect(b.info.unitScale).toBe(1);
      expectSameMotion(r.asset, b, 1e-5);
      r.asset.dispose();
      b.dispose();
    });
  }

  for (const file of gltfFiles) {
    it.skipIf(!hasData)(`${file}: every clip keeps its world joint positions through BVH`, () => {
      const a = loadOk(readData(file), file);
      expect(a.info.clips.length).toBeGreaterThan(0);
      const size = Math.max(1, a.info.figureHeight);
      for (let c = 0; c < a.info.clips.length; ++c) {
        const out = a.export('bvh', c);
        expect(out.ok, out.error).toBe(true);
        const b = loadOk(out.bytes, 'from-gltf.bvh', { unitScale: 1 });
        expect(b.info.jointNames.slice().sort()).toEqual(a.info.jointNames.slice().sort());
        expect(b.info.clips[0].frames).toBe(a.info.clips[c].frames);
        // Compare clip c of a with the only clip of b, by joint name.
        const pa = a.modelPositions(c);
        const pb = b.modelPositions(0);
        const na = a.info.jointNames.length;
        let worst = 0;
        a.info.jointNames.forEach((name, j) => {
          const k = b.info.jointNames.indexOf(name);
          for (let f = 0; f < a.info.clips[c].frames; ++f)
            for (let d = 0; d < 3; ++d) worst = Math.max(worst, Math.abs(pa[(f * na + j) * 3 + d] - pb[(f * na + k) * 3 + d]));
        });
        expect(worst, `clip ${c}`).toBeLessThan(1e-5 * size);
        b.dispose();
      }
      a.dispose();
    });
  }
});

describe('BVH bad input: clear errors with line numbers, no abort', () => {
  const good = chain(['0 0 0 0 0 0 0 0 0 0 0 0', '1 2 3 90 0 0 0 90 0 0 0 0']);
  const lineOf = (text, needle) => text.split('\n').findIndex((l) => l.includes(needle)) + 1;

  it('empty and blank files', () => {
    expect(loadError('')).toMatch(/empty/);
    expect(loadError(' \r\n\t\n')).toMatch(/empty/);
  });

  it('truncated files, cut at every character', () => {
    const whole = good.trimEnd(); // complete without its final newline: every shorter cut is broken
    for (let cut = 1; cut < whole.length; ++cut) expect(loadError(whole.slice(0, cut))).toMatch(/^bad\.bvh: line \d+: /);
    expect(loadError(good.slice(0, good.indexOf('ROOT') + 10))).toMatch(/line 2: file ends after joint 'Hips': missing '\{'/);
    expect(loadError(good.slice(0, good.indexOf('OFFSET 0 1 0')))).toMatch(/line 8: file ends inside joint 'Spine': missing '}'/);
    expect(loadError(good.slice(0, good.indexOf('MOTION')))).toMatch(/file ends before MOTION/);
    expect(loadError(good.slice(0, good.indexOf('1 2 3 90')))).toMatch(/line 24: file ends after 1 of the 2 frames/);
  });

  it.skipIf(!hasData)('a real file cut in its motion section', () => {
    const text = decode(readData('mocap/cmu_02_01_walk.bvh'));
    const cut = text.slice(0, Math.floor(text.length * 0.6));
    const lastNewline = Math.max(cut.lastIndexOf('\n'), 0);
    expect(loadError(cut.slice(0, lastNewline + 1))).toMatch(/line \d+: file ends after \d+ of the 344 frames/);
    expect(loadError(cut)).toMatch(/line \d+: (frame \d+ has \d+ values, the channels need 96|file ends after)/);
  });

  it('missing or extra braces', () => {
    const noOpen = good.replace('JOINT Head\n    {', 'JOINT Head');
    expect(loadError(noOpen)).toMatch(new RegExp(`line ${lineOf(noOpen, 'JOINT Head') + 1}: expected '\\{' after joint 'Head', found 'OFFSET'`));
    const noClose = good.replace(/}\nMOTION/, 'MOTION');
    expect(loadError(noClose)).toMatch(/line \d+: MOTION inside joint 'Hips': missing '}'/);
    expect(loadError(good.replace('MOTION', '}\nMOTION'))).toMatch(/line \d+: expected ROOT or MOTION, found '}'/);
  });

  it('a motion line with the wrong number of values names its line', () => {
    const text = good.replace('1 2 3 90 0 0 0 90 0 0 0 0', '1 2 3 90 0 0 0 90 0 0 0');
    expect(loadError(text)).toBe(`bad.bvh: line ${lineOf(text, '1 2 3 90')}: frame 1 has 11 values, the channels need 12`);
  });

  it('non-numeric, NaN and infinite values', () => {
    for (const bad of ['abc', 'nan', 'NaN', 'inf', '-inf', '1e999', '1.2.3', '--1']) {
      const text = good.replace('1 2 3 90', `1 2 ${bad} 90`);
      expect(loadError(text)).toMatch(new RegExp(`line ${lineOf(text, '1 2 ')}: frame 1, value 3: '.*' is not a finite number`));
    }
    expect(loadError(good.replace('OFFSET 0 1 0', 'OFFSET 0 nan 0'))).toMatch(/line 8: OFFSET of joint 'Spine': 'nan' is not a finite number/);
  });

  it('a Frames: count unlike the motion lines', () => {
    expect(loadError(good.replace('Frames: 2', 'Frames: 3'))).toMatch(/line \d+: file ends after 2 of the 3 frames/);
    expect(loadError(good.replace('Frames: 2', 'Frames: 1'))).toMatch(/line \d+: more motion lines than 'Frames: 1' says/);
    expect(loadError(good.replace('Frames: 2', 'Frames: two'))).toMatch(/Frames: 'two' is not a frame count/);
    expect(loadError(good.replace('Frame Time: 0.04', 'Frame Time: 0'))).toMatch(/Frame Time: '0' is not a positive number/);
  });

  it('other malformed hierarchies', () => {
    expect(loadError('ROOT x\n{\n}\n')).toMatch(/line 1: expected HIERARCHY, found 'ROOT'/);
    expect(loadError(good.replace('Zrotation Xrotation Yrotation\n    JOINT Head', 'Zrotation Wrotation Yrotation\n    JOINT Head'))).toMatch(
      /line 9: CHANNELS of joint 'Spine': unknown channel 'Wrotation'/,
    );
    expect(loadError(good.replace('    OFFSET 0 1 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    JOINT Head', '    CHANNELS 3 Zrotation Xrotation Yrotation\n    JOINT Head'))).toMatch(
      /line 6: joint 'Spine' has no OFFSET/,
    );
    expect(loadError(good.replace('JOINT Head', 'JOINT Spine'))).toMatch(/line 10: joint name 'Spine' is used twice \(first at line 6\)/);
    expect(loadError(good.replace('End Site', 'End Sight'))).toMatch(/expected 'End Site'/);
    expect(loadError('HIERARCHY\nMOTION\nFrames: 0\nFrame Time: 0.1\n')).toMatch(/no skeleton/);
    expect(loadError(`HIERARCHY\n${'JOINT a {\nOFFSET 0 0 0\n'.repeat(400)}`.replace('JOINT', 'ROOT'))).toMatch(/nested deeper/);
  });

  it('never leaves NaN in a successful import', () => {
    const a = loadOk(good.replace('1 2 3 90', '1e30 2 3 1e30'), 'huge.bvh', { unitScale: 1 });
    expect(a.clipLocal(0).every(Number.isFinite)).toBe(true);
    a.dispose();
  });
});
