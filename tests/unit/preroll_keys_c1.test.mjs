// Velocity-continuous keys (issue 17): the per-face rotations and stretches follow one C1 curve
// through every key, so a cloth or hair simulation run over the pre-roll sees no jolt at an
// intermediate shape. Measured per frame f as the per-vertex velocity change
// |X(f+1) - 2 X(f) + X(f-1)|, its mean and its largest over the vertices: at each intermediate key
// neither may exceed twice its largest value on the other frames. Keys stay exact.
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { createPreroll, makeMannequinArm, makeTube } from '../../wasm/js/preroll.mjs';
import { bboxDiagonal, maxDistance } from './geometry.mjs';

const core = await loadCore();

// Per frame 1..N-1 of a flat (N+1)*#V*3 sequence: { mean, max } of the per-vertex velocity change.
function velocityChanges(positions, count, frames) {
  const out = [];
  for (let f = 1; f < frames; f++) {
    const [a, b, c] = [f - 1, f, f + 1].map((g) => positions.subarray(g * count, (g + 1) * count));
    let sum = 0;
    let max = 0;
    for (let i = 0; i < count; i += 3) {
      const d = Math.hypot(c[i] - 2 * b[i] + a[i], c[i + 1] - 2 * b[i + 1] + a[i + 1], c[i + 2] - 2 * b[i + 2] + a[i + 2]);
      sum += d;
      max = Math.max(max, d);
    }
    out.push({ frame: f, mean: sum / (count / 3), max });
  }
  return out;
}

// The worst ratio, over the intermediate keys, of the velocity change there to the largest on the
// frames that are not intermediate keys (mean and max per vertex measured separately).
function jolt(positions, count, frames, keyFrames) {
  const changes = velocityChanges(positions, count, frames);
  const inner = keyFrames.slice(1, -1);
  const elsewhere = changes.filter((c) => !inner.includes(c.frame));
  const ratio = (what) => Math.max(...inner.map((k) => changes[k - 1][what])) / Math.max(...elsewhere.map((c) => c[what]));
  return { mean: ratio('mean'), max: ratio('max') };
}

function run(neutral, triangles, target, via, frames, extra = {}) {
  const r = createPreroll(core, { neutral, triangles, target, via, frames, ease: 'linear', align: 'none', ...extra });
  if (!r.ok) throw new Error(r.error);
  const seq = r.preroll.sequence('poisson', { crossings: false });
  const info = r.preroll.info;
  r.preroll.dispose();
  return { seq, info };
}

function expectKeysExact(seq, count, keyFrames, shapes) {
  const diag = bboxDiagonal(shapes[shapes.length - 1]);
  keyFrames.forEach((f, k) => {
    if (k === 0) return; // the neutral's frame is checked by the alignment tests (align none here)
    expect(maxDistance(seq.positions.subarray(f * count, (f + 1) * count), shapes[k])).toBeLessThanOrEqual(1e-4 * diag);
  });
}

describe('velocity-continuous keys on the tube bent 0° -> 150°', () => {
  const straight = makeTube(core, {});
  const target = makeTube(core, { bend: 150 }).target;
  const count = target.length;
  const N = 24;

  it('through one intermediate shape (60° at frame 8): no jolt at the key, keys exact', () => {
    const mid = makeTube(core, { bend: 60 }).target;
    const { seq, info } = run(straight.positions, straight.triangles, target, [{ name: 'bend 60', positions: mid, frame: 8 }], N);
    expect(info.keyFrames).toEqual([0, 8, N]);
    const j = jolt(seq.positions, count, N, info.keyFrames);
    console.log(`tube 0-60-150: velocity change at the key / largest elsewhere: mean ${j.mean.toFixed(2)}, max ${j.max.toFixed(2)}`);
    expect(j.mean).toBeLessThanOrEqual(2);
    expect(j.max).toBeLessThanOrEqual(2);
    expectKeysExact(seq, count, info.keyFrames, [straight.positions, mid, target]);
  });

  it('through two intermediate shapes (50° at frame 6, 100° at frame 13)', () => {
    const a = makeTube(core, { bend: 50 }).target;
    const b = makeTube(core, { bend: 100 }).target;
    const via = [{ name: 'bend 100', positions: b, frame: 13 }, { name: 'bend 50', positions: a, frame: 6 }];
    const { seq, info } = run(straight.positions, straight.triangles, target, via, N);
    expect(info.keyFrames).toEqual([0, 6, 13, N]);
    const j = jolt(seq.positions, count, N, info.keyFrames);
    console.log(`tube 0-50-100-150: velocity change at the keys / largest elsewhere: mean ${j.mean.toFixed(2)}, max ${j.max.toFixed(2)}`);
    expect(j.mean).toBeLessThanOrEqual(2);
    expect(j.max).toBeLessThanOrEqual(2);
    expectKeysExact(seq, count, info.keyFrames, [straight.positions, a, b, target]);
  });
});

describe('velocity-continuous keys on the mannequin raising its arm', () => {
  it('through the arm half raised (65° at frame 9 of 24)', () => {
    const m = makeMannequinArm(core, { degrees: 130 });
    const mid = makeMannequinArm(core, { degrees: 65 }).target;
    const N = 24;
    const { seq, info } = run(m.positions, m.triangles, m.target, [{ name: 'arm 65', positions: mid, frame: 9 }], N);
    const j = jolt(seq.positions, m.target.length, N, info.keyFrames);
    console.log(`mannequin arm 0-65-130: velocity change at the key / largest elsewhere: mean ${j.mean.toFixed(2)}, max ${j.max.toFixed(2)}`);
    expect(j.mean).toBeLessThanOrEqual(2);
    expect(j.max).toBeLessThanOrEqual(2);
    expectKeysExact(seq, m.target.length, info.keyFrames, [m.positions, mid, m.target]);
  });
});

describe('velocity match on top of an intermediate key', () => {
  it('the shot velocity is met and the key stays exact', () => {
    const straight = makeTube(core, {});
    const target = makeTube(core, { bend: 90 }).target;
    const next = makeTube(core, { bend: 94, twist: 3 }).target;
    const mid = makeTube(core, { bend: 40 }).target;
    const N = 24;
    const { seq, info } = run(straight.positions, straight.triangles, target, [{ name: 'bend 40', positions: mid, frame: 8 }], N, { shotNext: next });
    expect(info.matchFrames).toBe(8);
    const count = target.length;
    const last = seq.positions.subarray(N * count).map((x, i) => x - seq.positions[(N - 1) * count + i]);
    const shot = next.map((x, i) => x - target[i]);
    expect(maxDistance(last, shot) / maxDistance(shot, new Float32Array(shot.length))).toBeLessThan(0.03);
    expectKeysExact(seq, count, info.keyFrames, [straight.positions, mid, target]);
    expect(jolt(seq.positions, count, N, info.keyFrames).max).toBeLessThanOrEqual(2);
  });
});
