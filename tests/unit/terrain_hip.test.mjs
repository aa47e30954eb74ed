// Stage 6 (hip target) alone on a synthetic biped: one ankle target steps 15 cm down for 10
// frames, out of the straight leg's reach. The hips must drop by what each frame needs, start
// before the frame that needs it (the clip is baked, its future known), ramp within the
// acceleration budget, and stay at the root projection away from the step (no crouch).
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { hipOffsets } from '../../wasm/js/terrain.mjs';

const n = 120, fps = 30, halflife = 0.1, leg = 0.9, drop = 0.15, [first, last] = [50, 59], maxAccel = 0.004;
let core;

function synthetic() {
  const sockets = [], targets = [];
  for (const [l, x] of [[0, 0.1], [1, -0.1]])
    for (let f = 0; f < n; f++) {
      sockets.push(x, leg, 0.01 * f);
      targets.push(x, l === 1 && f >= first && f <= last ? -drop : 0, 0.01 * f);
    }
  return { sockets, targets };
}

describe('stage 6 hip target: the smooth drop closest to the root projection within the legs\' reach', () => {
  beforeAll(async () => {
    core = await loadCore();
  });

  it('every frame within reach, dropping ahead of time within the acceleration budget, no drop far from the step', () => {
    const { sockets, targets } = synthetic();
    const r = hipOffsets(core, sockets, targets, [leg, leg], halflife, fps, { maxAccel });
    expect(r.ok).toBe(true);
    const y = (f) => r.offsets[3 * f + 1];
    for (let f = 0; f < n; f++)
      for (let l = 0; l < 2; l++) {
        const i = 3 * (l * n + f);
        const d = Math.hypot(sockets[i] + r.offsets[3 * f] - targets[i], sockets[i + 1] + y(f) - targets[i + 1], sockets[i + 2] + r.offsets[3 * f + 2] - targets[i + 2]);
        expect(d).toBeLessThanOrEqual(leg * (1 + 1e-4));
      }
    expect(y(first - 3)).toBeLessThan(-0.01); // already on its way down 3 frames ahead
    expect(y(first)).toBeLessThanOrEqual(-drop + 1e-4);
    let accel = 0;
    for (let f = 1; f + 1 < n; f++) accel = Math.max(accel, Math.abs(y(f + 1) - 2 * y(f) + y(f - 1)));
    expect(accel).toBeLessThanOrEqual(maxAccel + 1e-6);
    // Back at the root projection within a second of the step, both ways (an eroded minimum
    // held the whole drop for 3 half-lives on either side).
    for (const f of [first - 30, last + 30, 0, n - 1]) expect(Math.abs(y(f))).toBeLessThan(1e-3);
    // Between the frames that need the whole drop the hips hold it.
    for (let f = first; f <= last; f++) expect(y(f)).toBeLessThanOrEqual(-drop + 1e-4);
  });

  it('a bent input leg: the hips drop where the target is farther than the input\'s socket-ankle distance', () => {
    const { sockets, targets } = synthetic();
    // The input's legs 5 cm shorter than straight: every frame already needs 5 cm more drop at
    // the step, and none elsewhere (the targets sit where the input's ankles are, 0.85 m down).
    const bent = new Array(2 * n).fill(leg - 0.05);
    for (let f = 0; f < n; f++) for (let l = 0; l < 2; l++) targets[3 * (l * n + f) + 1] += 0.05;
    const r = hipOffsets(core, sockets, targets, [leg, leg], halflife, fps, { bent, maxAccel });
    expect(r.ok).toBe(true);
    const y = (f) => r.offsets[3 * f + 1];
    expect(y(first)).toBeLessThanOrEqual(-drop + 1e-4);
    for (const f of [first - 30, last + 30]) expect(Math.abs(y(f))).toBeLessThan(1e-3);
  });

  it('rejects absurd timing', () => {
    const { sockets, targets } = synthetic();
    expect(hipOffsets(core, sockets, targets, [leg, leg], -1, fps).ok).toBe(false);
    expect(hipOffsets(core, sockets, targets, [leg, leg], halflife, 0).ok).toBe(false);
  });
});
