// The hard case of issue 17: the tube bent 150° and twisted 90°, whose faces turn past ~160°.
// The straightforward Poisson interpolation (the paper: shortest arcs, free volume, no
// intermediate shapes) against the defaults (sign-consistent paths, volume kept, the proposed
// intermediate shape added where the near-pi check fires), both measured here in JS against the
// same reference: each face's area linearly interpolated between the neutral and the target.
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { createPreroll, makeTube } from '../../wasm/js/preroll.mjs';

const core = await loadCore();
const N = 20;

function faceAreas(p, triangles, offset = 0) {
  const out = new Float64Array(triangles.length / 3);
  for (let f = 0; f < out.length; f++) {
    const [a, b, c] = [0, 1, 2].map((k) => offset + 3 * triangles[3 * f + k]);
    const u = [p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]];
    const v = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
    out[f] = 0.5 * Math.hypot(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]);
  }
  return out;
}

// Pooled 95th percentile over frames 1..N-1 of |A - lerp(A_neutral, A_target, f / N)| / lerp.
function areaP95(positions, triangles, neutral, target) {
  const a0 = faceAreas(neutral, triangles);
  const a1 = faceAreas(target, triangles);
  const count = neutral.length;
  const dev = [];
  for (let f = 1; f < N; f++) {
    const t = f / N;
    const a = faceAreas(positions, triangles, f * count);
    for (let i = 0; i < a.length; i++) {
      const ref = (1 - t) * a0[i] + t * a1[i];
      dev.push(Math.abs(a[i] - ref) / ref);
    }
  }
  dev.sort((x, y) => x - y);
  return dev[Math.ceil(0.95 * dev.length) - 1];
}

describe('the hard case: tube bent 150° and twisted 90°', () => {
  const t = makeTube(core, { bend: 150, twist: 90 });
  const base = { neutral: t.positions, triangles: t.triangles, target: t.target, frames: N, align: 'none', ease: 'linear' };
  const run = (options) => {
    const r = createPreroll(core, { ...base, ...options });
    if (!r.ok) throw new Error(r.error);
    const seq = r.preroll.sequence('poisson');
    const info = r.preroll.info;
    r.preroll.dispose();
    return { seq, info, p95: areaP95(seq.positions, t.triangles, t.positions, t.target) };
  };

  it('the defaults reach under half the straightforward interpolation\'s area deviation, with no self-crossing frame', () => {
    const paper = run({ path: 'shortest', volume: 'free', intermediates: 'none' });
    const consistentOnly = run({ intermediates: 'none' });
    const defaults = run({});
    console.log(
      `tube 150°+90°, p95 area deviation: straightforward ${paper.p95.toFixed(3)} (${paper.seq.selfIntersections.length} crossing frames), ` +
        `consistent paths ${consistentOnly.p95.toFixed(3)}, defaults ${defaults.p95.toFixed(3)} ` +
        `(proposal at frame ${defaults.info.proposals[0]?.frame}: ${defaults.info.proposals[0]?.areaP95Before.toFixed(3)} -> ${defaults.info.proposals[0]?.areaP95After.toFixed(3)})`,
    );
    // The near-pi check fires on the given keys, so the defaults pass through one proposed shape.
    expect(defaults.info.nearPi.length).toBe(1);
    expect(defaults.info.nearPi[0].maxAngleDegrees).toBeGreaterThan(160);
    expect(defaults.info.givenKeyFrames).toEqual([0, N]);
    expect(defaults.info.proposals).toHaveLength(1);
    expect(defaults.info.keyFrames).toEqual([0, defaults.info.proposals[0].frame, N]);
    expect(paper.seq.selfIntersections.length).toBeGreaterThan(0);
    expect(defaults.p95).toBeLessThanOrEqual(paper.p95 / 2);
    expect(defaults.p95).toBeLessThan(consistentOnly.p95);
    expect(defaults.seq.selfIntersections).toEqual([]);
    // No jolt where the sequence passes the proposal: the largest velocity change (any coordinate) there is
    // within twice the largest on the other frames.
    const count = t.positions.length;
    const change = (f) => {
      let m = 0;
      const p = defaults.seq.positions;
      for (let i = 0; i < count; i++) m = Math.max(m, Math.abs(p[(f + 1) * count + i] - 2 * p[f * count + i] + p[(f - 1) * count + i]));
      return m;
    };
    const key = defaults.info.proposals[0].frame;
    const elsewhere = Math.max(...Array.from({ length: N - 1 }, (_, i) => i + 1).filter((f) => f !== key).map(change));
    expect(change(key)).toBeLessThanOrEqual(2 * elsewhere);
    // The core's own figure is against the same reference (the given keys), not the proposal.
    expect(defaults.seq.areaP95).toBeCloseTo(defaults.p95, 3);
  });

  it('the proposal does real work: its frame\'s deviation falls by the rigid fitting, and the sequence improves through it', () => {
    const r = createPreroll(core, { ...base, intermediates: 'none' });
    const p = r.preroll.propose(0);
    const plain = r.preroll.sequence('poisson', { crossings: false });
    r.preroll.dispose();
    expect(p.ok).toBe(true);
    // The frame of the largest deviation of the sign-consistent path, as interpolated.
    const worst = plain.measures.slice(1, N).reduce((a, m, i) => (m.areaP95 > a.p95 ? { p95: m.areaP95, frame: i + 1 } : a), { p95: -1 });
    expect(p.frame).toBe(worst.frame);
    expect(p.areaP95Before).toBeCloseTo(worst.p95, 6);
    expect(p.areaP95After).toBeLessThan(0.9 * p.areaP95Before);
    // Accepted as an intermediate shape even the straightforward paths improve (no crossing).
    const accepted = run({ path: 'shortest', volume: 'free', intermediates: 'none', via: [{ name: 'proposed', positions: p.positions, frame: p.frame }] });
    const paper = run({ path: 'shortest', volume: 'free', intermediates: 'none' });
    expect(accepted.p95).toBeLessThan(paper.p95 / 2);
    expect(accepted.seq.selfIntersections).toEqual([]);
  });
});
