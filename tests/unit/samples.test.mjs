// The built-in samples, checked through the WASM API: the mannequin is one closed, outward,
// skinned surface on a CMU-style skeleton with heel/ball/toe joints; the walk really walks
// (root speed, planted feet found by a simple speed + height rule, heel strike before toe off).
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';

let core, mannequin, walk;
beforeAll(async () => {
  core = await loadCore();
  mannequin = core.sample('mannequin');
  walk = core.sample('walk');
});

const vec = (a, i) => [a[3 * i], a[3 * i + 1], a[3 * i + 2]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => Math.sqrt(dot(a, a));

describe('sample list and errors', () => {
  it('lists both samples and refuses an unknown one with a message', () => {
    expect(core.sampleNames()).toEqual(expect.arrayContaining(['walk', 'mannequin']));
    expect(mannequin.ok).toBe(true);
    expect(walk.ok).toBe(true);
    const bad = core.sample('zombie');
    expect(bad.ok).toBe(false);
    expect(bad.error).toMatch(/zombie/);
  });
});

describe('mannequin skeleton', () => {
  const at = (info, rest, name) => {
    // model-space rest position by summing offsets (rest rotations are identity, checked below)
    let j = info.jointNames.indexOf(name);
    const p = [0, 0, 0];
    while (j >= 0) {
      for (let k = 0; k < 3; ++k) p[k] += rest[10 * j + k];
      j = info.parents[j];
    }
    return p;
  };

  it('has CMU names, heel/ball/toe joints per foot on the ground, A-pose arms, 1.75 m', () => {
    const { info } = mannequin.asset;
    const rest = mannequin.asset.restLocal();
    const parentOf = (n) => info.jointNames[info.parents[info.jointNames.indexOf(n)]];
    for (let j = 0; j < info.jointNames.length; ++j)
      expect(Math.abs(rest[10 * j + 6]), `${info.jointNames[j]} rest rotation`).toBeCloseTo(1, 6);
    for (const L of ['Left', 'Right']) {
      for (const n of ['UpLeg', 'Leg', 'Foot', 'Shoulder', 'Arm', 'ForeArm', 'Hand']) expect(info.jointNames).toContain(L + n);
      expect(parentOf(`${L}Heel`)).toBe(`${L}Foot`);
      expect(parentOf(`${L}ToeBase`)).toBe(`${L}Foot`);
      expect(parentOf(`${L}Toe_End`)).toBe(`${L}ToeBase`);
      const heel = at(info, rest, `${L}Heel`), ball = at(info, rest, `${L}ToeBase`), toe = at(info, rest, `${L}Toe_End`);
      for (const p of [heel, ball, toe]) expect(Math.abs(p[1])).toBeLessThan(1e-5);
      expect(heel[2]).toBeLessThan(ball[2]); // facing +Z
      expect(ball[2]).toBeLessThan(toe[2]);
      const arm = sub(at(info, rest, `${L}ForeArm`), at(info, rest, `${L}Arm`));
      const below = (Math.atan2(-arm[1], Math.hypot(arm[0], arm[2])) * 180) / Math.PI;
      expect(below).toBeGreaterThan(35);
      expect(below).toBeLessThan(50);
      expect(Math.sign(arm[0])).toBe(L === 'Left' ? 1 : -1); // the figure's left is +X
    }
    for (const n of ['Hips', 'Spine', 'Spine1', 'Neck', 'Head']) expect(info.jointNames).toContain(n);
    expect(info.figureHeight).toBeGreaterThan(1.7);
    expect(info.figureHeight).toBeLessThan(1.8);
  });
});

describe('mannequin mesh', () => {
  it('is one closed, consistently oriented manifold with 5k-20k triangles, outward and 1.6-1.9 m tall', () => {
    const m = mannequin.asset.mesh(0);
    const P = m.positions, I = m.indices;
    const nf = I.length / 3, nv = P.length / 3;
    expect(nf).toBeGreaterThanOrEqual(5000);
    expect(nf).toBeLessThanOrEqual(20000);
    // Every directed edge once, and its reverse once: closed, edge-manifold, consistently oriented.
    const directed = new Map();
    for (let f = 0; f < nf; ++f)
      for (let k = 0; k < 3; ++k) {
        const key = I[3 * f + k] * nv + I[3 * f + ((k + 1) % 3)];
        directed.set(key, (directed.get(key) ?? 0) + 1);
      }
    let bad = 0;
    for (const [key, count] of directed) {
      const a = Math.floor(key / nv), b = key % nv;
      if (count !== 1 || directed.get(b * nv + a) !== 1) ++bad;
    }
    expect(bad).toBe(0);
    expect(directed.size).toBe(3 * nf);
    // One connected piece.
    const parent = Int32Array.from({ length: nv }, (_, i) => i);
    const find = (x) => (parent[x] === x ? x : (parent[x] = find(parent[x])));
    for (let f = 0; f < nf; ++f) for (let k = 1; k < 3; ++k) parent[find(I[3 * f])] = find(I[3 * f + k]);
    const roots = new Set();
    for (let v = 0; v < nv; ++v) roots.add(find(v));
    expect(roots.size).toBe(1);
    // Enclosed volume (divergence theorem) is positive: the triangles face outwards.
    let volume = 0;
    let agree = 0;
    for (let f = 0; f < nf; ++f) {
      const [a, b, c] = [0, 1, 2].map((k) => vec(P, I[3 * f + k]));
      volume += dot(a, cross(b, c)) / 6;
      const n = cross(sub(b, a), sub(c, a));
      const vn = [0, 1, 2].map((k) => vec(m.normals, I[3 * f + k])).reduce((s, x) => [s[0] + x[0], s[1] + x[1], s[2] + x[2]]);
      if (dot(n, vn) > 0) ++agree;
    }
    expect(volume).toBeGreaterThan(0.04); // a 1.75 m person is ~0.07 m^3; a slim mannequin a bit less
    expect(volume).toBeLessThan(0.1);
    expect(agree / nf).toBeGreaterThan(0.99); // vertex normals point the way the faces do
    let lo = Infinity, hi = -Infinity, worstNormal = 0;
    for (let v = 0; v < nv; ++v) {
      lo = Math.min(lo, P[3 * v + 1]);
      hi = Math.max(hi, P[3 * v + 1]);
      worstNormal = Math.max(worstNormal, Math.abs(norm(vec(m.normals, v)) - 1));
    }
    expect(worstNormal).toBeLessThan(1e-4);
    expect(hi - lo).toBeGreaterThan(1.6);
    expect(hi - lo).toBeLessThan(1.9);
    expect(lo).toBeGreaterThan(-0.01); // standing on the ground
  });

  it('is skinned: 4 weights per vertex summing to 1 on valid joints, inverse binds from the rest pose', () => {
    const m = mannequin.asset.mesh(0);
    const J = mannequin.asset.info.jointNames.length;
    const nv = m.positions.length / 3;
    expect(m.skinJoints.length).toBe(4 * nv);
    const used = new Set();
    let worstSum = 0, negative = 0, badJoint = 0;
    for (let v = 0; v < nv; ++v) {
      let sum = 0;
      for (let k = 0; k < 4; ++k) {
        const w = m.skinWeights[4 * v + k];
        if (w < 0) ++negative;
        if (m.skinJoints[4 * v + k] >= J) ++badJoint;
        if (w > 0) used.add(m.skinJoints[4 * v + k]);
        sum += w;
      }
      worstSum = Math.max(worstSum, Math.abs(sum - 1));
    }
    expect(worstSum).toBeLessThan(1e-5);
    expect(negative).toBe(0);
    expect(badJoint).toBe(0);
    const names = mannequin.asset.info.jointNames;
    for (const n of ['Head', 'Spine1', 'LeftForeArm', 'RightHand', 'LeftLeg', 'RightFoot', 'LeftToeBase'])
      expect(used.has(names.indexOf(n)), n).toBe(true);
    // Smooth falloff: some vertices blend thigh and shin across the knee.
    const thigh = names.indexOf('LeftUpLeg'), shin = names.indexOf('LeftLeg');
    let blended = 0;
    for (let v = 0; v < nv; ++v) {
      let wt = 0, ws = 0;
      for (let k = 0; k < 4; ++k) {
        if (m.skinJoints[4 * v + k] === thigh) wt = m.skinWeights[4 * v + k];
        if (m.skinJoints[4 * v + k] === shin) ws = m.skinWeights[4 * v + k];
      }
      if (wt > 0.2 && ws > 0.2) ++blended;
    }
    expect(blended).toBeGreaterThan(20);
    // rest model matrix * inverse bind = identity for every joint
    const model = mannequin.asset.modelMatrices(0, 0);
    let worst = 0;
    for (let j = 0; j < J; ++j)
      for (let r = 0; r < 4; ++r)
        for (let c = 0; c < 4; ++c) {
          let s = 0;
          for (let k = 0; k < 4; ++k) s += model[16 * j + 4 * k + r] * m.inverseBind[16 * j + 4 * c + k];
          worst = Math.max(worst, Math.abs(s - (r === c ? 1 : 0)));
        }
    expect(worst).toBeLessThan(1e-5);
  });

  it('"mannequin" holds one rest frame; "walk" has the same skeleton and mesh', () => {
    const { info } = mannequin.asset;
    expect(info.clips).toEqual([expect.objectContaining({ name: 'rest', frames: 1 })]);
    expect(Array.from(mannequin.asset.clipLocal(0))).toEqual(Array.from(mannequin.asset.restLocal()));
    expect(walk.asset.info.jointNames).toEqual(info.jointNames);
    expect(walk.asset.mesh(0).indices.length).toBe(mannequin.asset.mesh(0).indices.length);
  });
});

// Footstep detection as the paper's simple rule: a joint is down when it is low and slow.
const DOWN_HEIGHT = 0.02; // m
const DOWN_SPEED = 0.3; // m/s, central difference

function footTracks(asset) {
  const { info } = asset;
  const clip = info.clips[0];
  const P = asset.modelPositions(0);
  const J = info.jointNames.length;
  const pos = (f, j) => vec(P, f * J + j);
  const track = (name) => {
    const j = info.jointNames.indexOf(name);
    const p = [], down = [];
    for (let f = 0; f < clip.frames; ++f) p.push(pos(f, j));
    for (let f = 0; f < clip.frames; ++f) {
      const a = Math.max(f - 1, 0), b = Math.min(f + 1, clip.frames - 1);
      const speed = (norm(sub(p[b], p[a])) * clip.fps) / (b - a);
      down.push(p[f][1] < DOWN_HEIGHT && speed < DOWN_SPEED);
    }
    return { p, down };
  };
  return { clip, pos, J, track };
}

function runs(flags) {
  const out = [];
  for (let f = 0; f < flags.length; ++f)
    if (flags[f] && (f === 0 || !flags[f - 1])) {
      let e = f;
      while (e + 1 < flags.length && flags[e + 1]) ++e;
      out.push({ start: f, end: e });
    }
  return out;
}

describe('walk clip', () => {
  it('is 30 fps, 4-5 s, with the root moving along +Z at about 1.4 m/s', () => {
    const { clip, pos } = footTracks(walk.asset);
    expect(clip.name).toBe('walk');
    expect(clip.fps).toBe(30);
    expect(clip.duration).toBeGreaterThanOrEqual(4);
    expect(clip.duration).toBeLessThanOrEqual(5);
    const a = pos(0, 0), b = pos(clip.frames - 1, 0);
    const speed = Math.hypot(b[0] - a[0], b[2] - a[2]) / clip.duration;
    expect(speed).toBeGreaterThan(1.3);
    expect(speed).toBeLessThan(1.5);
    expect(Math.abs(b[0] - a[0])).toBeLessThan(0.05); // straight ahead, +Z
    expect(b[2] - a[2]).toBeGreaterThan(0);
    // pelvis bob and sway exist but stay small
    let ylo = Infinity, yhi = -Infinity, xlo = Infinity, xhi = -Infinity;
    for (let f = 0; f < clip.frames; ++f) {
      const p = pos(f, 0);
      [ylo, yhi, xlo, xhi] = [Math.min(ylo, p[1]), Math.max(yhi, p[1]), Math.min(xlo, p[0]), Math.max(xhi, p[0])];
    }
    expect(yhi - ylo).toBeGreaterThan(0.02);
    expect(yhi - ylo).toBeLessThan(0.08);
    expect(xhi - xlo).toBeGreaterThan(0.02);
    expect(xhi - xlo).toBeLessThan(0.08);
  });

  it('never puts a joint more than 5 mm below the ground', () => {
    const { clip, pos, J } = footTracks(walk.asset);
    let lowest = Infinity;
    for (let f = 0; f < clip.frames; ++f) for (let j = 0; j < J; ++j) lowest = Math.min(lowest, pos(f, j)[1]);
    expect(lowest).toBeGreaterThan(-0.005);
  });

  it('has planted steps, found by speed + height, going heel strike -> foot flat -> toe off', () => {
    const { clip, track } = footTracks(walk.asset);
    let steps = 0;
    for (const L of ['Left', 'Right']) {
      const heel = track(`${L}Heel`), ball = track(`${L}ToeBase`), toe = track(`${L}Toe_End`);
      const joints = [heel, ball, toe];
      const footDown = heel.down.map((_, f) => joints.some((t) => t.down[f]));
      const phases = runs(footDown);
      expect(phases.length, `${L} contacts`).toBeGreaterThanOrEqual(3);
      steps += phases.length;

      // Each joint touches the ground (within a few mm) while it is down.
      for (const t of joints)
        for (const r of runs(t.down)) {
          const ys = t.p.slice(r.start, r.end + 1).map((p) => p[1]);
          expect(Math.min(...ys)).toBeGreaterThan(-0.003);
          expect(Math.min(...ys)).toBeLessThan(0.003);
        }

      for (const r of phases) {
        if (r.start === 0 || r.end === clip.frames - 1) continue; // cut by the clip's ends
        const first = (t) => t.down.findIndex((d, f) => d && f >= r.start && f <= r.end);
        const last = (t) => r.end - t.down.slice(r.start, r.end + 1).reverse().findIndex((d) => d);
        expect(first(heel), `${L} heel strikes first`).toBe(r.start);
        expect(first(heel)).toBeLessThan(first(toe));
        expect(last(heel)).toBeLessThan(last(toe)); // heel rises before the toe leaves
        expect(last(toe), `${L} toe leaves last`).toBe(r.end);
        expect(first(ball)).toBeGreaterThan(first(heel)); // rolls onto the ball
        expect(last(ball)).toBeLessThanOrEqual(last(toe));
      }

      // The contact point (the slowest joint down on both frames) does not slide.
      for (let f = 0; f + 1 < clip.frames; ++f) {
        if (!footDown[f] || !footDown[f + 1]) continue;
        const speeds = joints.filter((t) => t.down[f] && t.down[f + 1]).map((t) => norm(sub(t.p[f + 1], t.p[f])) * clip.fps);
        if (speeds.length === 0) continue; // pivot hand-over between two joints
        expect(Math.min(...speeds), `${L} frame ${f}`).toBeLessThan(0.05);
      }
    }
    expect(steps).toBeGreaterThanOrEqual(6);
  });
});
