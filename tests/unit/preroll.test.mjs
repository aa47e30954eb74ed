// Pre-roll by Poisson shape interpolation on the generated tube of issue 5: quality against the
// issue's table, exact endpoints and intermediate shapes, the near-pi case of seed figure 5.14
// and its fixes, and clean errors.
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { createPreroll, makeMannequinArm, makeTube } from '../../wasm/js/preroll.mjs';
import { bboxDiagonal, maxDistance } from './geometry.mjs';

const core = await loadCore();

function tube(bend, twist) {
  const t = makeTube(core, { bend, twist });
  expect(t.ok).toBe(true);
  return t;
}

function prepare(options) {
  const r = createPreroll(core, options);
  if (!r.ok) throw new Error(r.error);
  return r.preroll;
}

function transform(m, p) {
  const out = new Float32Array(p.length);
  for (let i = 0; i < p.length; i += 3)
    for (let r = 0; r < 3; r++) out[i + r] = m[r] * p[i] + m[4 + r] * p[i + 1] + m[8 + r] * p[i + 2] + m[12 + r];
  return out;
}

const N = 20;
// The reference: a straightforward correct Poisson interpolation on this tube, as printed
// (two significant digits; volumes in %).
const table = [
  { name: 'bend 90°', bend: 90, twist: 0, poisson: '0.055', linear: '0.50', poissonVol: '2.2', linearVol: '29' },
  { name: 'twist 170°', bend: 0, twist: 170, poisson: '0.086', linear: '0.81', poissonVol: '0.6', linearVol: '49' },
  { name: 'bend 120° + twist 90°', bend: 120, twist: 90, poisson: '0.12', linear: '0.78', poissonVol: '1.8', linearVol: '48' },
  { name: 'bend 150°', bend: 150, twist: 0, poisson: '0.29', linear: '0.85', poissonVol: '17', linearVol: '55' },
];
// "At least as good as the printed number": below it plus half a unit of its last digit.
const upTo = (text, scale = 1) => {
  const decimals = text.includes('.') ? text.split('.')[1].length : 0;
  return (Number(text) + 0.5 * 10 ** -decimals) * scale;
};

describe('generated tube', () => {
  it('is closed, ~3k triangles, and holds the volume of its polygonal cylinder', () => {
    const t = tube(0, 0);
    expect(t.triangles.length / 3).toBeGreaterThan(2900);
    expect(t.triangles.length / 3).toBeLessThan(3300);
    const p = prepare({ neutral: t.positions, triangles: t.triangles, target: t.positions, frames: 2, align: 'none' });
    expect(p.info.closed).toBe(true);
    const v = p.frame(0).measures.volume;
    const polygon = 0.5 * 32 * Math.sin((2 * Math.PI) / 32); // area of the 32-gon of radius 1
    expect(v).toBeCloseTo(polygon * 10, 3);
    p.dispose();
  });
});

describe.each(table)('quality on the tube: $name', (c) => {
  const t = tube(c.bend, c.twist);
  const base = { neutral: t.positions, triangles: t.triangles, target: t.target, frames: N };

  it('the paper method (shortest paths, free volume, no alignment) is at least as good as the reference; linear blending is far worse', () => {
    const p = prepare({ ...base, align: 'none', path: 'shortest', volume: 'free', intermediates: 'none' });
    const poisson = p.sequence('poisson');
    const linear = p.sequence('linear');
    expect(poisson.areaP95).toBeLessThanOrEqual(upTo(c.poisson));
    expect(poisson.volumeDeviationMax).toBeLessThanOrEqual(upTo(c.poissonVol, 0.01));
    expect(linear.areaP95).toBeGreaterThan(0.9 * Number(c.linear));
    expect(linear.volumeDeviationMax).toBeGreaterThan(0.009 * Number(c.linearVol));
    expect(poisson.areaP95).toBeLessThan(linear.areaP95 / 2.5);
    p.dispose();
  });

  it('the default (sign-consistent paths, volume kept) is at least as good on area and volume, and strictly better near pi', () => {
    const p = prepare({ ...base, align: 'none' });
    const s = p.sequence('poisson');
    expect(s.areaP95).toBeLessThanOrEqual(upTo(c.poisson));
    expect(s.volumeDeviationMax).toBeLessThanOrEqual(upTo(c.poissonVol, 0.01));
    // The volume constraint is met to first order: well under the reference's volume change.
    expect(s.volumeDeviationMax).toBeLessThan(0.001);
    if (c.bend === 150) {
      expect(s.areaP95).toBeLessThan(Number(c.poisson) / 2);
      expect(s.volumeDeviationMax).toBeLessThan((0.01 * Number(c.poissonVol)) / 10);
    }
    expect(s.selfIntersections).toEqual([]);
    p.dispose();
  });

  it('endpoints are exact and motion is continuous (no step over 3x the median)', () => {
    const p = prepare({ ...base, align: 'auto' });
    const diag = bboxDiagonal(t.target);
    const last = p.frame(N);
    expect(maxDistance(last.positions, t.target)).toBeLessThan(1e-5 * diag);
    const first = p.frame(0);
    expect(maxDistance(first.positions, transform(p.info.alignment, t.positions))).toBeLessThan(1e-5 * diag);
    const s = p.sequence('poisson');
    expect(s.stepRatio).toBeGreaterThan(0.99);
    expect(s.stepRatio).toBeLessThan(3);
    p.dispose();
  });
});

describe('why the default keeps the volume (bend 120° + twist 90°)', () => {
  const t = tube(120, 90);
  const base = { neutral: t.positions, triangles: t.triangles, target: t.target, frames: N, align: 'none', volume: 'free', intermediates: 'none' };

  it('sign-consistent paths carry the sheared faces past pi, as their true path does, and the free solve swells', () => {
    const consistent = prepare({ ...base, path: 'consistent' });
    const shortest = prepare({ ...base, path: 'shortest' });
    // Faces in the bend's inner side turn by up to ~184° on the way the generating bend takes them;
    // shortest arcs send those the other way round.
    expect(consistent.info.nearPi[0].longWayFaces).toBeGreaterThan(10);
    expect(shortest.info.nearPi[0].longWayFaces).toBe(0);
    const c = consistent.sequence('poisson');
    const s = shortest.sequence('poisson');
    expect(c.areaP95).toBeLessThan(0.8 * s.areaP95);
    // Unconstrained, the right paths give more swelling (3.1%) than the table's 1.8%, which the wrong
    // ones happen to offset; the shortest paths also cross the tube through itself.
    expect(c.volumeDeviationMax).toBeGreaterThan(0.01 * Number(table[2].poissonVol));
    expect(s.volumeDeviationMax).toBeLessThanOrEqual(upTo(table[2].poissonVol, 0.01));
    expect(s.selfIntersections.length).toBeGreaterThan(0);
    expect(c.selfIntersections).toEqual([]);
    // The check can be left out; the frames are the same.
    const quick = shortest.sequence('poisson', { crossings: false });
    expect(quick.selfIntersections).toEqual([]);
    expect(quick.areaP95).toBe(s.areaP95);
    consistent.dispose();
    shortest.dispose();
  });
});

describe('self-intersecting in-between frames are flagged', () => {
  it('bend 150° by shortest paths and by linear blending: which frames, how many pairs, where', () => {
    const t = tube(150, 0);
    const p = prepare({ neutral: t.positions, triangles: t.triangles, target: t.target, frames: N, align: 'none', path: 'shortest', intermediates: 'none' });
    for (const s of [p.sequence('poisson'), p.sequence('linear')]) {
      expect(s.selfIntersections.length).toBeGreaterThan(2);
      for (const c of s.selfIntersections) {
        expect(c.frame).toBeGreaterThan(0);
        expect(c.frame).toBeLessThan(N);
        expect(c.pairs).toBeGreaterThan(0);
        expect(c.faces.length).toBeGreaterThanOrEqual(2);
        // The crossing faces are on the part that bends: above the pivot at 30% of the length at rest.
        let y = 0;
        for (const f of c.faces) for (let k = 0; k < 3; k++) y += t.positions[3 * t.triangles[3 * f + k] + 1] / (3 * c.faces.length);
        expect(y).toBeGreaterThan(3);
        expect(c.centre.length).toBe(3);
      }
    }
    p.dispose();
  });

  it('a mesh of duplicated vertices (every triangle its own corners) is welded for the solve: same frames, no crossings', () => {
    const t = tube(90, 0);
    // Split every triangle into its own three corners: neighbours now share positions, not indices.
    const n = t.triangles.length;
    const split = (pos) => {
      const out = new Float32Array(3 * n);
      for (let i = 0; i < n; i++) out.set(pos.subarray(3 * t.triangles[i], 3 * t.triangles[i] + 3), 3 * i);
      return out;
    };
    const triangles = Uint32Array.from({ length: n }, (_, i) => i);
    const p = prepare({ neutral: split(t.positions), triangles, target: split(t.target), frames: 6, align: 'none' });
    const q = prepare({ neutral: t.positions, triangles: t.triangles, target: t.target, frames: 6, align: 'none' });
    // The seams are welded for the solve: the same closed surface, the same frames, nothing crossing.
    expect(p.info.closed).toBe(true);
    const a = p.sequence('poisson');
    const b = q.sequence('poisson');
    expect(a.selfIntersections).toEqual([]);
    const mid = p.frame(3).positions;
    const ref = q.frame(3).positions;
    let worst = 0;
    for (let i = 0; i < n; i++)
      for (let k = 0; k < 3; k++) worst = Math.max(worst, Math.abs(mid[3 * i + k] - ref[3 * t.triangles[i] + k]));
    expect(worst).toBeLessThan(1e-5);
    expect(a.volumeDeviationMax).toBeCloseTo(b.volumeDeviationMax, 6);
    p.dispose();
    q.dispose();
  });
});

describe('generated case: the mannequin raises an arm overhead', () => {
  const m = makeMannequinArm(core, { degrees: 130 });
  const base = { neutral: m.positions, triangles: m.triangles, target: m.target, frames: N };

  it('is the closed 12k-triangle mannequin with the left hand above the head', () => {
    expect(m.ok).toBe(true);
    expect(m.triangles.length / 3).toBe(12000);
    let top = -Infinity;
    let headTop = -Infinity;
    for (let i = 0; i < m.target.length; i += 3) {
      top = Math.max(top, m.target[i + 1]);
      headTop = Math.max(headTop, m.positions[i + 1]);
    }
    expect(top).toBeGreaterThan(headTop + 0.3);
    const p = prepare({ ...base, frames: 2 });
    expect(p.info.closed).toBe(true);
    p.dispose();
  });

  it('Poisson keeps area and volume where linear blending shrinks the arm through the body', () => {
    const p = prepare(base);
    const diag = bboxDiagonal(m.target);
    expect(maxDistance(p.frame(N).positions, m.target)).toBeLessThan(1e-5 * diag);
    expect(maxDistance(p.frame(0).positions, transform(p.info.alignment, m.positions))).toBeLessThan(1e-5 * diag);
    const poisson = p.sequence('poisson');
    const linear = p.sequence('linear');
    // Most of the body does not move, so the pooled p95 is small for both; the arm is where they differ.
    expect(poisson.areaP95).toBeLessThan(0.01);
    expect(linear.areaP95).toBeGreaterThan(20 * poisson.areaP95);
    expect(linear.volumeDeviationMax).toBeGreaterThan(0.03);
    expect(poisson.volumeDeviationMax).toBeLessThan(0.001);
    expect(poisson.stepRatio).toBeLessThan(3);
    expect(poisson.selfIntersections).toEqual([]);
    expect(linear.selfIntersections.length).toBeGreaterThan(0);
    p.dispose();
  });
});

describe('alignment', () => {
  it('a rigid motion of the whole shape is undone by Procrustes: every frame is that motion', () => {
    const t = tube(0, 0);
    const a = Math.PI / 3;
    // Rotation about X by 60° plus a shift, column-major.
    const m = [1, 0, 0, 0, 0, Math.cos(a), Math.sin(a), 0, 0, -Math.sin(a), Math.cos(a), 0, 2, -1, 0.5, 1];
    const target = transform(m, t.positions);
    const p = prepare({ neutral: t.positions, triangles: t.triangles, target, frames: 10, align: 'auto' });
    for (let k = 0; k < 16; k++) expect(p.info.alignment[k]).toBeCloseTo(m[k], 5);
    const mid = p.frame(5);
    expect(maxDistance(mid.positions, target)).toBeLessThan(1e-5 * bboxDiagonal(target));
    p.dispose();
  });

  it('without alignment a rigid rotation is interpolated rigidly: no area or volume change', () => {
    const t = tube(0, 0);
    const a = (2 * Math.PI) / 3;
    const m = [Math.cos(a), Math.sin(a), 0, 0, -Math.sin(a), Math.cos(a), 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
    const p = prepare({ neutral: t.positions, triangles: t.triangles, target: transform(m, t.positions), frames: 10, align: 'none' });
    const s = p.sequence('poisson');
    expect(s.areaP95).toBeLessThan(1e-5);
    expect(s.volumeDeviationMax).toBeLessThan(1e-5);
    expect(p.sequence('linear').volumeDeviationMax).toBeGreaterThan(0.2);
    p.dispose();
  });

  it('a user matrix is applied to the neutral as given', () => {
    const t = tube(90, 0);
    const m = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.25, 0, 0, 1];
    const p = prepare({ neutral: t.positions, triangles: t.triangles, target: t.target, frames: 8, align: 'matrix', matrix: m });
    expect(maxDistance(p.frame(0).positions, transform(m, t.positions))).toBeLessThan(1e-5);
    p.dispose();
  });
});

describe('near pi (seed figures 5.14 and 5.15)', () => {
  // A 200° twist: past pi the shortest arcs of neighbouring faces go opposite ways round.
  const t = tube(0, 200);
  const half = tube(0, 100);
  const base = { neutral: t.positions, triangles: t.triangles, target: t.target, frames: N, align: 'none', intermediates: 'none' };

  it('shortest paths diverge, and the faces are reported with where they are', () => {
    const p = prepare({ ...base, path: 'shortest' });
    const s = p.sequence('poisson');
    expect(s.areaP95).toBeGreaterThan(0.25);
    expect(p.info.nearPi.length).toBe(1);
    const r = p.info.nearPi[0];
    expect(r.nearPiFaces).toBeGreaterThan(100);
    expect(r.maxAngleDegrees).toBeGreaterThan(175);
    expect(r.faces.length).toBeGreaterThanOrEqual(r.nearPiFaces);
    // The twist passes pi between 30% and 70% of the length (y 3..7) and stays past it above.
    expect(r.centre[1]).toBeGreaterThan(5);
    p.dispose();
  });

  it('one intermediate shape fixes it, measurably', () => {
    const shortest = prepare({ ...base, path: 'shortest' });
    const broken = shortest.sequence('poisson').areaP95;
    shortest.dispose();
    const p = prepare({ ...base, path: 'shortest', via: [{ name: 'twist 100', positions: half.target, frame: N / 2 }] });
    const s = p.sequence('poisson');
    expect(s.areaP95).toBeLessThan(broken / 2.5);
    expect(s.areaP95).toBeLessThan(0.12);
    expect(p.info.nearPi.length).toBe(0);
    // The sequence passes exactly through the intermediate shape at its frame.
    const mid = p.frame(N / 2);
    expect(maxDistance(mid.positions, half.target)).toBeLessThan(1e-5 * bboxDiagonal(half.target));
    expect(p.info.keyFrames).toEqual([0, N / 2, N]);
    p.dispose();
  });

  it('sign-consistent paths fix it without an intermediate shape, and propose one', () => {
    const p = prepare({ ...base, path: 'consistent' });
    const s = p.sequence('poisson');
    expect(s.areaP95).toBeLessThan(0.12);
    expect(p.info.nearPi[0].longWayFaces).toBeGreaterThan(0);
    const proposal = p.propose(0);
    expect(proposal.ok).toBe(true);
    // The frame of the largest area deviation, fitted rigidly: its deviation is lower than as interpolated.
    expect(proposal.frame).toBeGreaterThan(0);
    expect(proposal.frame).toBeLessThan(N);
    expect(proposal.areaP95After).toBeLessThan(proposal.areaP95Before);
    expect(proposal.areaP95Before).toBeCloseTo(s.measures[proposal.frame].areaP95, 6);
    p.dispose();
    // Accepting the proposal with the paper's shortest paths gives a sequence as good.
    const q = prepare({ ...base, path: 'shortest', via: [{ name: 'proposed', positions: proposal.positions, frame: proposal.frame }] });
    expect(q.sequence('poisson').areaP95).toBeLessThan(0.12);
    q.dispose();
  });
});

describe('timing', () => {
  const t = tube(90, 0);
  const base = { neutral: t.positions, triangles: t.triangles, target: t.target, align: 'none' };

  it('hold frames stay on the neutral, then the motion starts', () => {
    const p = prepare({ ...base, frames: 12, hold: 4 });
    const f0 = p.frame(0).positions;
    for (let f = 1; f <= 4; f++) expect(maxDistance(p.frame(f).positions, f0)).toBeLessThan(1e-9);
    expect(maxDistance(p.frame(5).positions, f0)).toBeGreaterThan(1e-3);
    expect(p.info.keyFrames).toEqual([4, 12]);
    p.dispose();
  });

  it('smooth ease starts and ends slower than linear timing and agrees at the middle', () => {
    const lin = prepare({ ...base, frames: 10, ease: 'linear' });
    const smooth = prepare({ ...base, frames: 10, ease: 'smooth' });
    const f0 = lin.frame(0).positions;
    const stepLin = maxDistance(lin.frame(1).positions, f0);
    const stepSmooth = maxDistance(smooth.frame(1).positions, f0);
    expect(stepSmooth).toBeLessThan(stepLin / 2);
    expect(maxDistance(lin.frame(5).positions, smooth.frame(5).positions)).toBeLessThan(1e-6);
    lin.dispose();
    smooth.dispose();
  });
});

describe('errors are values naming the problem', () => {
  const t = tube(90, 0);
  const base = { neutral: t.positions, triangles: t.triangles, target: t.target, frames: 10 };
  const error = (options) => {
    const r = createPreroll(core, options);
    expect(r.ok).toBe(false);
    return r.error;
  };

  it('mismatched topology', () => {
    expect(error({ ...base, target: t.target.subarray(0, t.target.length - 3) })).toMatch(/target has \d+ vertices but the neutral has \d+/);
    const other = t.triangles.slice();
    [other[0], other[1]] = [other[1], other[0]];
    expect(error({ ...base, targetTriangles: other })).toMatch(/target: triangle 0 differs/);
    expect(error({ ...base, via: [{ name: 'half', positions: t.positions.subarray(3), frame: 5 }] })).toMatch(/intermediate shape 'half'.*topology/);
  });

  it('degenerate triangles in the neutral', () => {
    const neutral = t.positions.slice();
    const [a, b] = [t.triangles[0], t.triangles[1]];
    neutral.set(neutral.subarray(3 * a, 3 * a + 3), 3 * b); // collapse an edge of triangle 0
    expect(error({ ...base, neutral })).toMatch(/neutral: \d+ degenerate triangles?.*first is triangle 0/);
    const repeated = t.triangles.slice();
    repeated[2] = repeated[0];
    expect(error({ ...base, triangles: repeated })).toMatch(/degenerate/);
    expect(error({ ...base, triangles: new Uint32Array([0, 1, 99999]) })).toMatch(/triangle 0 uses vertex 99999/);
  });

  it('bad frame numbers', () => {
    expect(error({ ...base, frames: 0 })).toMatch(/frames must be at least 1/);
    expect(error({ ...base, frames: 2.5 })).toMatch(/frames must be a whole number/);
    expect(error({ ...base, hold: 10 })).toMatch(/hold must be in 0..9/);
    for (const frame of [0, 10, 11, -3])
      expect(error({ ...base, via: [{ name: 'mid', positions: t.positions, frame }] })).toMatch(/'mid' is at frame -?\d+: intermediate frames must lie in 1..9/);
    expect(
      error({ ...base, via: [{ name: 'a', positions: t.positions, frame: 4 }, { name: 'b', positions: t.positions, frame: 4 }] }),
    ).toMatch(/two intermediate shapes at frame 4/);
    const p = prepare(base);
    expect(p.frame(11).error).toMatch(/frame 11 is outside 0..10/);
    expect(p.frame(3, 'cubic').error).toMatch(/method must be poisson or linear/);
    expect(p.propose(1).error).toMatch(/no key segment 1/);
    p.dispose();
  });

  it('bad options', () => {
    expect(error({ ...base, ease: 'bouncy' })).toMatch(/ease must be linear or smooth/);
    expect(error({ ...base, align: 'sideways' })).toMatch(/align must be/);
    expect(error({ ...base, align: 'matrix', matrix: [1, 2, 3] })).toMatch(/16 numbers/);
    expect(error({ ...base, align: 'matrix', matrix: new Array(16).fill(0) })).toMatch(/affine|invertible/);
    const nan = t.target.slice();
    nan[7] = NaN;
    expect(error({ ...base, target: nan })).toMatch(/target: vertex 2 is not finite/);
  });
});
