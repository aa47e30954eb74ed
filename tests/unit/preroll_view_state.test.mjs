// The pre-roll view's pure parts: its edits in the share link (web/views/preroll/preroll-state.mjs)
// and the figures it computes for the rig route (measures.mjs), checked against the core's own
// figures of a Poisson sequence.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { createPreroll, makeTube } from '../../wasm/js/preroll.mjs';
import { decodeHash, defaultState, encodeState } from '../../web/app/state.mjs';
import { enclosedVolume, faceAreas, sequenceFigures } from '../../web/views/preroll/measures.mjs';
import { alignMatrix, defaultPreroll, localShapes, MAX_SHOT_URL_FRAMES, MAX_VIA, rotationQuaternion, setFix, validatePreroll } from '../../web/views/preroll/preroll-state.mjs';
import { objFrameName, objSequenceZip } from '../../web/views/preroll/export.mjs';
import { shapeOfAsset } from '../../wasm/js/preroll.mjs';
import { paramDefaults } from '../../wasm/js/params.mjs';
import { MAX_URL_CHARS } from '../../web/app/content.mjs';
import { strFromU8, unzipSync } from 'fflate';

let core;
beforeAll(async () => {
  core = await loadCore();
});

const edits = {
  ...defaultPreroll(),
  align: { rotate: [10, -20, 35], translate: [0.5, -1, 2], scale: 1.25 },
  via: [{ source: 'proposed', frame: 12 }, { source: 'rig', at: 7, frame: 9 }, { source: 'file', name: 'arm up.obj', frame: 5 },
    { source: 'url', url: 'https://example.org/shapes/arm%20mid.obj?v=2', frame: 7 }],
  fixes: [{ key: 1, joint: 'lhumerus', rotate: [0, 0, -60] }, { key: 2, joint: 'rradius', rotate: [45, 0, 0] }],
  files: { neutral: 'rest pose.obj', target: '' },
  urls: { neutral: '', target: '/shapes/shot_0001.glb' },
};

describe('pre-roll edits in the link', () => {
  it('round-trip exactly in a short hash, and the default state has none', () => {
    const state = { ...defaultState(), mode: 'preroll', preroll: edits };
    const hash = '#' + encodeState(state);
    // The edits cost a few hundred characters on top of the whole state (all of it: no mesh).
    expect(hash.length - encodeState({ ...state, preroll: defaultPreroll() }).length).toBeLessThan(320);
    expect(decodeHash(hash)).toEqual({ state, problems: [], fromLink: true });
    expect(defaultState().preroll).toEqual(defaultPreroll());
  });

  it('bad parts fall back, bad entries are dropped, each with a problem', () => {
    const r = validatePreroll({
      align: { rotate: [0, 0, 500], translate: [0, 0, 0], scale: 1 },
      via: [{ source: 'proposed', frame: 3 }, { source: 'file', frame: 2 }, { source: 'file', name: '', frame: 2 }, { source: 'rig', frame: 4 }, { source: 'proposed', frame: 1.5 }],
      fixes: [{ key: 0, joint: 'lfemur', rotate: [1, 2, 3] }, { key: 0, joint: '<script>', rotate: [0, 0, 0] }, { key: 99, joint: 'head', rotate: [0, 0, 0] }],
      files: { neutral: 7 },
      extra: 1,
    });
    expect(r.preroll.align).toEqual(defaultPreroll().align);
    expect(r.preroll.via).toEqual([{ source: 'proposed', frame: 3 }]);
    expect(r.preroll.fixes).toEqual([{ key: 0, joint: 'lfemur', rotate: [1, 2, 3] }]);
    expect(r.preroll.files).toEqual({ neutral: '', target: '' });
    expect(r.problems).toHaveLength(5);
    expect(validatePreroll({ via: Array.from({ length: MAX_VIA + 3 }, () => ({ source: 'proposed', frame: 5 })) }).preroll.via).toHaveLength(MAX_VIA);
    expect(validatePreroll('x').problems).toEqual(['preroll: expected an object']);
  });

  it('setFix replaces one (key, joint) and a zero turn removes it', () => {
    let fixes = setFix([], 1, 'lhumerus', [0, 10, 0]);
    fixes = setFix(fixes, 2, 'lhumerus', [5, 0, 0]);
    fixes = setFix(fixes, 1, 'lhumerus', [0, 20, 0]);
    expect(fixes).toEqual([{ key: 2, joint: 'lhumerus', rotate: [5, 0, 0] }, { key: 1, joint: 'lhumerus', rotate: [0, 20, 0] }]);
    expect(setFix(fixes, 2, 'lhumerus', [0, 0, 0])).toEqual([{ key: 1, joint: 'lhumerus', rotate: [0, 20, 0] }]);
  });

  it('the rotation vector gives a unit quaternion of that angle about that axis', () => {
    const q = rotationQuaternion([0, 0, 90]);
    expect(q[2]).toBeCloseTo(Math.SQRT1_2, 12);
    expect(q[3]).toBeCloseTo(Math.SQRT1_2, 12);
    const r = rotationQuaternion([30, -40, 120]);
    expect(Math.hypot(...r)).toBeCloseTo(1, 12);
    expect(2 * Math.acos(r[3]) * 180 / Math.PI).toBeCloseTo(Math.hypot(30, 40, 120), 9);
    expect(r[0] / r[1]).toBeCloseTo(30 / -40, 12);
  });

  it('the manual matrix is what the core applies to the neutral (frame 0 = matrix x neutral)', () => {
    const tube = makeTube(core, { segments: 12, rings: 10, bend: 60 });
    const matrix = alignMatrix(edits.align);
    const r = createPreroll(core, { neutral: tube.positions, triangles: tube.triangles, target: tube.target, frames: 4, align: 'matrix', matrix });
    expect(r.ok, r.error).toBe(true);
    Array.from(r.preroll.info.alignment).forEach((x, i) => expect(x).toBeCloseTo(matrix[i], 5));
    const f0 = r.preroll.frame(0).positions;
    const [x, y, z] = tube.positions.subarray(30, 33);
    const expected = [0, 1, 2].map((k) => matrix[k] * x + matrix[4 + k] * y + matrix[8 + k] * z + matrix[12 + k]);
    expected.forEach((e, k) => expect(f0[30 + k]).toBeCloseTo(e, 4));
    // The rotation part is R scaled: its columns have length `scale`, and they are orthogonal.
    const col = (c) => matrix.slice(4 * c, 4 * c + 3);
    for (let c = 0; c < 3; c++) expect(Math.hypot(...col(c))).toBeCloseTo(1.25, 12);
    expect(col(0).reduce((s, v, k) => s + v * col(1)[k], 0)).toBeCloseTo(0, 12);
    r.preroll.dispose();
  });
});

describe('shapes by URL in the link', () => {
  it('bad URLs are problems naming the shape, never exceptions; the other parts stay', () => {
    const long = 'https://example.org/' + 'a'.repeat(MAX_URL_CHARS);
    const r = validatePreroll({
      urls: { neutral: 'javascript:alert(1)', target: 'https://example.org/t.obj' },
      via: [{ source: 'url', url: 'ftp://example.org/m.obj', frame: 3 }, { source: 'url', url: long, frame: 4 }, { source: 'url', frame: 5 },
        { source: 'url', url: 'm.obj', frame: 6 }],
    });
    expect(r.preroll.urls).toEqual({ neutral: '', target: 'https://example.org/t.obj' });
    expect(r.preroll.via).toEqual([{ source: 'url', url: 'm.obj', frame: 6 }]);
    expect(r.problems).toEqual([
      'preroll.via: intermediate shape dropped: only http(s) URLs can be loaded, not "ftp:"',
      `preroll.via: intermediate shape dropped: the URL is too long (${long.length} characters, at most ${MAX_URL_CHARS})`,
      'preroll.via: intermediate shape dropped: bad URL (undefined)',
      `preroll.via: bad or extra intermediate shapes dropped (at most ${MAX_VIA})`,
      'preroll.urls.neutral: only http(s) URLs can be loaded, not "javascript:"; the neutral is not loaded',
    ]);
    expect(validatePreroll({ urls: { target: 'http://[::1' } }).problems).toEqual(['preroll.urls.target: "http://[::1" is not a URL; the target is not loaded']);
    expect(validatePreroll({ urls: 'x' }).problems).toEqual(['preroll.urls: expected { neutral, target } URLs']);
    // Untrusted values of every type in every URL slot: no exception, always a valid preroll.
    for (const bad of [null, 7, {}, [], '', ' ', 'data:text/plain,v 0 0 0', 'x'.repeat(5000), '\u0000', { toString: () => 'https://x' }]) {
      const v = validatePreroll({ urls: { neutral: bad, target: bad }, via: [{ source: 'url', url: bad, frame: 1 }] });
      for (const url of [...Object.values(v.preroll.urls), ...v.preroll.via.map((x) => x.url)]) expect(typeof url).toBe('string');
    }
  });

  it('a shot URL: one GLB/glTF, or one name.%04d.obj pattern with its frame count; bad ones are problems, the shot not loaded', () => {
    const glb = { shotUrl: 'https://example.org/shots/run.glb?v=3' };
    expect(validatePreroll(glb)).toEqual({ preroll: { ...defaultPreroll(), ...glb, shotFrames: 0 }, problems: [] });
    const objs = { shotUrl: '/shots/bend.%04d.obj', shotFrames: 11 };
    expect(validatePreroll(objs).preroll).toMatchObject(objs);
    expect(validatePreroll({ shotUrl: 'bend.%d.obj', shotFrames: MAX_SHOT_URL_FRAMES }).problems).toEqual([]);
    // The link round trip keeps it.
    const state = { ...defaultState(), mode: 'preroll', preroll: { ...defaultPreroll(), ...objs } };
    expect(decodeHash('#' + encodeState(state)).state.preroll).toMatchObject(objs);
    const problem = (raw) => validatePreroll(raw).problems;
    expect(problem({ shotUrl: 'bend.%04d.obj' })).toEqual([`preroll.shotUrl: the URL pattern bend.%04d.obj needs its frame count, 2..${MAX_SHOT_URL_FRAMES} (frames 0 .. count-1); the shot is not loaded`]);
    for (const frames of [1, 2.5, MAX_SHOT_URL_FRAMES + 1, '11', null, -3]) expect(problem({ shotUrl: 'b.%04d.obj', shotFrames: frames })[0]).toMatch(/needs its frame count/);
    expect(problem({ shotUrl: 'run.glb', shotFrames: 4 })).toEqual(['preroll.shotUrl: a frame count is only for a URL pattern such as name.%04d.obj; the shot is not loaded']);
    expect(problem({ shotUrl: '%04d/b.%04d.obj', shotFrames: 4 })[0]).toMatch(/has 2 frame patterns .*one at most/);
    expect(problem({ shotFrames: 4 })).toEqual(['preroll.shotUrl: a frame count without a shot URL; the shot is not loaded']);
    expect(problem({ shotUrl: 'file:///tmp/run.glb' })).toEqual(['preroll.shotUrl: only http(s) URLs can be loaded, not "file:"; the shot is not loaded']);
    // Untrusted values of every type: no exception, always a valid preroll (a bad shot URL is none).
    for (const bad of [null, 7, {}, [], ' ', 'data:,x', 'x'.repeat(5000), { toString: () => 'https://x' }])
      for (const frames of [undefined, bad]) {
        const v = validatePreroll({ shotUrl: bad, shotFrames: frames });
        expect(typeof v.preroll.shotUrl).toBe('string');
        expect(Number.isInteger(v.preroll.shotFrames)).toBe(true);
      }
  });

  it('a local shot file is among what a link cannot carry, a shot by URL is not', () => {
    const params = { ...paramDefaults(), 'preroll.shot': 'file' };
    expect(localShapes({ ...defaultPreroll(), shotFile: 'run.glb' }, params)).toEqual(['shot run.glb']);
    expect(localShapes(defaultPreroll(), params)).toEqual(['shot (not loaded)']);
    expect(localShapes({ ...defaultPreroll(), shotUrl: 'https://example.org/run.glb' }, params)).toEqual([]);
    expect(localShapes({ ...defaultPreroll(), shotFile: 'run.glb' }, paramDefaults())).toEqual([]); // the sample's shot
  });

  it('local shapes are what a link cannot carry; URL shapes are not among them', () => {
    const params = { ...paramDefaults(), 'preroll.shape': 'file' };
    expect(localShapes(edits, params)).toEqual(['neutral rest pose.obj', 'intermediate arm up.obj']);
    expect(localShapes({ ...edits, via: [], urls: { neutral: 'n.obj', target: 't.obj' } }, params)).toEqual([]);
    expect(localShapes({ ...edits, via: [] }, paramDefaults())).toEqual([]); // the tube: built in
  });
});

describe('OBJ sequence export', () => {
  it('zips frames 0..N through the core writer; each file re-imports to the sequence exactly', () => {
    const tube = makeTube(core, { segments: 10, rings: 8, bend: 80, twist: 30 });
    const frames = 5;
    const r = createPreroll(core, { neutral: tube.positions, triangles: tube.triangles, target: tube.target, frames, align: 'auto' });
    expect(r.ok, r.error).toBe(true);
    const seq = r.preroll.sequence('poisson');
    const zip = objSequenceZip('preroll-poisson', frames, (f) => r.preroll.exportObj(f, 'poisson', 'preroll'));
    expect(zip.ok, zip.error).toBe(true);
    const files = unzipSync(zip.bytes);
    expect(Object.keys(files)).toEqual(Array.from({ length: frames + 1 }, (_, f) => objFrameName('preroll-poisson', f)));
    expect(objFrameName('preroll-poisson', 12)).toBe('preroll-poisson.0012.obj');
    const V = tube.positions.length;
    for (const [f, name] of Object.keys(files).entries()) {
      expect(strFromU8(files[name])).toMatch(/^(#.*\n)*(o|g) /m);
      const a = core.loadAsset(files[name], name);
      expect(a.ok, a.error).toBe(true);
      const s = shapeOfAsset(a.asset, name);
      a.asset.dispose();
      expect(Array.from(s.triangles)).toEqual(Array.from(tube.triangles));
      expect(Array.from(s.positions)).toEqual(Array.from(seq.positions.subarray(f * V, (f + 1) * V)));
    }
    // Frame 0 is the aligned neutral (auto alignment turns it towards the target), frame N the target.
    const last = seq.positions.subarray(frames * V);
    expect(Math.max(...tube.target.map((x, i) => Math.abs(x - last[i])))).toBeLessThan(1e-5);
    const failed = objSequenceZip('x', 3, (f) => (f === 2 ? { ok: false, error: 'broken' } : r.preroll.exportObj(f)));
    expect(failed).toEqual({ ok: false, error: 'x.0002.obj: broken' });
    r.preroll.dispose();
  });
});

describe('rig-route figures', () => {
  it('match the core figures of the same sequence (pooled p95, volume deviation, per-face deviation)', () => {
    const tube = makeTube(core, { segments: 16, rings: 24, bend: 90, twist: 60 });
    const frames = 8;
    const r = createPreroll(core, { neutral: tube.positions, triangles: tube.triangles, target: tube.target, frames, ease: 'linear' });
    expect(r.ok, r.error).toBe(true);
    for (const method of ['poisson', 'linear']) {
      const seq = r.preroll.sequence(method);
      const V = tube.positions.length;
      const meshes = Array.from({ length: frames + 1 }, (_, f) => seq.positions.slice(f * V, (f + 1) * V));
      const mine = sequenceFigures(meshes, tube.triangles, (f) => f / frames);
      expect(mine.areaP95).toBeGreaterThan(0.001);
      expect(mine.areaP95).toBeCloseTo(seq.areaP95, 4);
      expect(mine.volumeDeviationMax).toBeCloseTo(seq.volumeDeviationMax, 4);
      const core4 = r.preroll.frame(4, method).faceDeviation;
      let worst = 0;
      for (let k = 0; k < core4.length; k++) worst = Math.max(worst, Math.abs(core4[k] - mine.faceDeviation[4][k]));
      expect(worst).toBeLessThan(1e-4);
    }
    // Volume and area of the closed tube: near a cylinder's (radius 1, length 10, 16 sides).
    const area = faceAreas(tube.positions, tube.triangles).reduce((s, a) => s + a, 0);
    expect(enclosedVolume(tube.positions, tube.triangles)).toBeGreaterThan(0.9 * Math.PI * 10);
    expect(enclosedVolume(tube.positions, tube.triangles)).toBeLessThan(Math.PI * 10);
    expect(area).toBeGreaterThan(0.9 * 2 * Math.PI * 11);
    r.preroll.dispose();
  });
});
