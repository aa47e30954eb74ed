// The walk view's contact discs and ankle trails (web/views/walk/markers.mjs) on the built-in walk
// adapted onto the default stairs: one disc per contact of each foot point, the adapted clip's
// discs on the ground (the ground's own ray cast is the reference), the input's below the steps it
// walks through, and the trails the ankle joints' own positions.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { adapt } from '../../wasm/js/terrain.mjs';
import { buildGround } from '../../web/views/walk/adapt-job.mjs';
import { anklePaths, contactDiscs } from '../../web/views/walk/markers.mjs';
import { defaultTerrain } from '../../web/views/walk/terrain-state.mjs';

let core, walk, ground, adapted;
const figure = (asset) => ({ info: asset.info, asset, height: () => asset.info.figureHeight });
beforeAll(async () => {
  core = await loadCore();
  walk = core.sample('walk').asset;
  ground = buildGround(core, walk, 0, defaultTerrain(), null).ground;
  adapted = adapt(core, walk, ground, { clip: 0 });
  expect(adapted.ok).toBe(true);
});
afterAll(() => {
  adapted?.asset.dispose();
  ground?.dispose();
  walk?.dispose();
});

/** Height of the disc over the ground under it (the ground's ray cast from above). */
function heightsOverGround(discs) {
  const points = discs.flatMap((d) => [d.position.x, d.position.y, d.position.z]);
  const hits = ground.project(points, { above: 2, below: 2 });
  return discs.map((d, i) => (hits.hit[i] ? d.position.y - hits.points[i * 3 + 1] : NaN));
}

describe('contact discs and ankle trails', () => {
  it('one disc per contact of each foot point, with its leg; the adapted clip\'s lie on the stairs', () => {
    const { report } = adapted;
    const discs = contactDiscs(figure(adapted.asset), 0, report);
    const contacts = report.points.reduce((n, p) => n + p.ranges.length, 0);
    expect(discs).toHaveLength(contacts);
    expect(contacts).toBeGreaterThan(10); // 121 frames of walking, several foot points
    for (const d of discs) expect(d.leg).toBe(report.points.find((p) => p.name === d.point).leg);
    const over = heightsOverGround(discs);
    expect(over.every(Number.isFinite)).toBe(true);
    expect(Math.max(...over.map(Math.abs))).toBeLessThan(0.01); // a locked point stands on the step

    // The input walks on the flat through the steps: its later discs are a riser or more under them.
    const input = heightsOverGround(contactDiscs(figure(walk), 0, report));
    expect(Math.min(...input)).toBeLessThan(-defaultTerrain().riser + 0.01);
  });

  it('a locked point stays on its disc: under 5 mm across every contact of the adapted walk', () => {
    const fig = figure(adapted.asset);
    let worst = 0;
    for (const p of adapted.report.points)
      for (const [first, last] of p.ranges) {
        const [disc] = contactDiscs(fig, 0, { points: [{ ...p, ranges: [[first, last]] }] });
        for (let f = first; f <= last; ++f) {
          const [at] = contactDiscs(fig, 0, { points: [{ ...p, ranges: [[f, f]] }] });
          worst = Math.max(worst, Math.hypot(at.position.x - disc.position.x, at.position.z - disc.position.z));
        }
      }
    expect(worst).toBeLessThan(0.005);
  });

  it('the trails are the ankle joints\' positions, one per leg, every frame', () => {
    const { report } = adapted;
    const paths = anklePaths(figure(adapted.asset), 0, report);
    expect(paths.map((p) => p.leg)).toEqual(report.legs.map((_, i) => i));
    const all = adapted.asset.modelPositions(0), J = walk.info.jointNames.length, frames = all.length / (J * 3);
    for (const { leg, positions } of paths) {
      const j = walk.info.jointNames.indexOf(report.legs[leg].ankle);
      expect(positions).toHaveLength(frames * 3);
      for (const f of [0, 37, frames - 1]) expect(Array.from(positions.subarray(f * 3, f * 3 + 3))).toEqual(Array.from(all.subarray((f * J + j) * 3, (f * J + j) * 3 + 3)));
    }
  });
});
