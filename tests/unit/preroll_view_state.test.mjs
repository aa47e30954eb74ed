// The pre-roll view's pure parts: its edits in the share link (web/views/preroll/preroll-state.mjs)
// and the figures it computes for the rig route (measures.mjs), checked against the core's own
// figures of a Poisson sequence.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { createPreroll, makeTube } from '../../wasm/js/preroll.mjs';
import { decodeHash, defaultState, encodeState } from '../../web/app/state.mjs';
import { enclosedVolume, faceAreas, sequenceFigures } from '../../web/views/preroll/measures.mjs';
import { alignMatrix, defaultPreroll, MAX_VIA, rotationQuaternion, setFix, validatePreroll } from '../../web/views/preroll/preroll-state.mjs';

let core;
beforeAll(async () => {
  core = await loadCore();
});

const edits = {
  align: { rotate: [10, -20, 35], translate: [0.5, -1, 2], scale: 1.25 },
  via: [{ source: 'proposed', frame: 12 }, { source: 'rig', at: 7, frame: 9 }, { source: 'file', name: 'arm up.obj', frame: 5 }],
  fixes: [{ key: 1, joint: 'lhumerus', rotate: [0, 0, -60] }, { key: 2, joint: 'rradius', rotate: [45, 0, 0] }],
  files: { neutral: 'rest pose.obj', target: 'shot_0001.glb' },
};

describe('pre-roll edits in the link', () => {
  it('round-trip exactly in a short hash, and the default state has none', () => {
    const state = { ...defaultState(), mode: 'preroll', preroll: edits };
    const hash = '#' + encodeState(state);
    // The edits cost a few hundred characters on top of the whole state (all of it: no mesh).
    expect(hash.length - encodeState({ ...state, preroll: defaultPreroll() }).length).toBeLessThan(250);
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
