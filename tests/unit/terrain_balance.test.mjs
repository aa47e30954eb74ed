// Counter-balancing on the real CMU walk (stage 8): the hips shift so the centre of mass leans
// forward stepping up and back stepping down, and holds on flat ground. The centre of mass is
// measured here from the adapted joints by Winter's segment fractions (thigh 0.100 at 0.433 of
// its length from the hip, shank 0.0465 at 0.433, foot 0.0145 at the ankle, the rest of the
// body at the hips), the support as the mean of the ankles whose foot is down.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { adapt, groundFromPreset, placePreset } from '../../wasm/js/terrain.mjs';
import { hasData, readData } from './data.mjs';

const file = 'mocap/cmu_02_01_walk.bvh';
const grounds = {
  flat: { kind: 'flat' },
  'stairs up': { kind: 'stairs', riser: 0.17, tread: 0.3, count: 10 },
  'stairs down': { kind: 'stairs', riser: -0.17, tread: 0.3, count: 10 },
};
const runs = {};

/** Mean over the frames with a foot down of the centre of mass's horizontal offset from the support: { distance, along } (m). */
function comToSupport(asset, report, heading) {
  const names = asset.info.jointNames, J = names.length, p = asset.modelPositions(0);
  const at = (f, name) => {
    const j = names.indexOf(name);
    return [p[3 * (f * J + j)], p[3 * (f * J + j) + 1], p[3 * (f * J + j) + 2]];
  };
  const [dx, dz] = [Math.sin(heading), Math.cos(heading)];
  const rest = 1 - report.legs.length * (0.1 + 0.0465 + 0.0145);
  let distance = 0, along = 0, count = 0;
  for (let f = report.firstFrame; f < asset.info.clips[0].frames; f++) {
    const com = at(f, report.hip).map((v) => rest * v);
    const support = [0, 0, 0];
    let down = 0;
    report.legs.forEach((leg, l) => {
      const u = at(f, leg.upper), k = at(f, leg.knee), a = at(f, leg.ankle);
      for (let i = 0; i < 3; i++) com[i] += 0.1 * (u[i] + 0.433 * (k[i] - u[i])) + 0.0465 * (k[i] + 0.433 * (a[i] - k[i])) + 0.0145 * a[i];
      if (report.pivots[l][f] >= 0) {
        for (let i = 0; i < 3; i++) support[i] += a[i];
        down++;
      }
    });
    if (!down) continue;
    const [ox, oz] = [com[0] - support[0] / down, com[2] - support[2] / down];
    distance += Math.hypot(ox, oz);
    along += ox * dx + oz * dz;
    count++;
  }
  return { distance: distance / count, along: along / count };
}

describe.skipIf(!hasData)('adapt: counter-balancing by the centre of mass (CMU 02_01 walk)', () => {
  beforeAll(async () => {
    const core = await loadCore();
    const input = core.loadAsset(readData(file), file).asset;
    for (const [name, preset] of Object.entries(grounds)) {
      const placed = placePreset(core, input, preset, { ahead: 1 });
      const { ground } = groundFromPreset(core, placed.preset);
      const on = adapt(core, input, ground), off = adapt(core, input, ground, { params: { balance: false } });
      expect(on.ok && off.ok).toBe(true);
      const heading = placed.preset.heading ?? 0;
      const [dx, dz] = [Math.sin(heading), Math.cos(heading)];
      const a = on.report.hipOffset, b = off.report.hipOffset;
      let lean = 0;
      for (let f = 0; 3 * f < a.length; f++) lean += (a[3 * f] - b[3 * f]) * dx + (a[3 * f + 2] - b[3 * f + 2]) * dz;
      runs[name] = { lean: lean / (a.length / 3), on: comToSupport(on.asset, on.report, heading), off: comToSupport(off.asset, off.report, heading), metrics: on.report.metrics };
      for (const x of [on.asset, off.asset, ground]) x.dispose();
    }
    input.dispose();
  });

  it('leans back stepping down (the supporting feet\' height over the root ground leant back only 0.3 cm)', () => {
    expect(runs['stairs down'].lean).toBeLessThan(-0.01);
  });

  it('stepping down the centre of mass comes back over the support: nearer the supporting ankles, less far ahead of them', () => {
    const { on, off } = runs['stairs down'];
    expect(on.distance).toBeLessThan(off.distance);
    expect(on.along).toBeLessThan(off.along - 0.01);
  });

  it('still leans forward stepping up and holds on flat ground (|lean| < 5 mm), with no step in the root height', () => {
    expect(runs['stairs up'].lean).toBeGreaterThan(0.01);
    expect(runs['stairs up'].on.along).toBeGreaterThan(runs['stairs up'].off.along);
    expect(Math.abs(runs.flat.lean)).toBeLessThan(0.005);
    for (const { metrics } of Object.values(runs)) expect(metrics.rootAccelOutput).toBeLessThanOrEqual(metrics.rootAccelInput + 0.01);
  });
});
