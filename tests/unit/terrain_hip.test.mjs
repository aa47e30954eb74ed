// Stage 6 (hip target) alone on a synthetic biped: one ankle target steps 15 cm down for 10
// frames, out of the straight leg's reach. The hips must drop by what each frame needs, start
// before the frame that needs it (the clip is baked, its future known) and ramp without a step.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { hipOffsets } from '../../wasm/js/terrain.mjs';

const n = 80, fps = 30, halflife = 0.1, leg = 0.9, drop = 0.15, [first, last] = [30, 39];
let core;

describe('stage 6 hip target: look-ahead drop into the legs\' reach', () => {
  beforeAll(async () => {
    core = await loadCore();
  });

  it('every frame within reach, dropping before it is needed, vertical acceleration bounded by the drop over (2r+1)²', () => {
    const sockets = [], targets = [];
    for (const [l, x] of [[0, 0.1], [1, -0.1]])
      for (let f = 0; f < n; f++) {
        sockets.push(x, leg, 0.01 * f);
        targets.push(x, l === 1 && f >= first && f <= last ? -drop : 0, 0.01 * f);
      }
    const r = hipOffsets(core, sockets, targets, [leg, leg], halflife, fps);
    expect(r.ok).toBe(true);
    const y = (f) => r.offsets[3 * f + 1];
    for (let f = 0; f < n; f++) {
      for (let l = 0; l < 2; l++) {
        const i = 3 * (l * n + f);
        const d = Math.hypot(sockets[i] + r.offsets[3 * f] - targets[i], sockets[i + 1] + y(f) - targets[i + 1], sockets[i + 2] + r.offsets[3 * f + 2] - targets[i + 2]);
        expect(d).toBeLessThanOrEqual(leg * (1 + 1e-4));
      }
    }
    const w = 2 * Math.round(halflife * fps) + 1;
    expect(y(first - 3)).toBeLessThan(-0.01); // already on its way down 3 frames ahead
    expect(y(first)).toBeLessThanOrEqual(-drop + 1e-4);
    let accel = 0;
    for (let f = 1; f + 1 < n; f++) accel = Math.max(accel, Math.abs(y(f + 1) - 2 * y(f) + y(f - 1)));
    expect(accel).toBeLessThanOrEqual(drop / (w * w) + 1e-5);
    expect(Math.abs(y(0))).toBeLessThan(1e-6);
    expect(Math.abs(y(n - 1))).toBeLessThan(1e-6);
  });
});
