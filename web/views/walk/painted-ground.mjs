// A ground plus brush strokes, resampled as a height field. Core calls only, no three.js, so the
// crowd's workers build the same ground as the walk view.
import { groundFromHeightField } from '../../../wasm/js/terrain.mjs';
import { strokeFalloff } from './terrain-state.mjs';

const CELL = 0.05; // finest height field spacing (m)
const PROBE_HEIGHT = 50; // rays sampling the base start this far above and end this far below y = 0

/**
 * `base` (a Ground) plus `strokes`, sampled over the xz bounds b = { x0, x1, z0, z1 } with at most
 * `samples` points a side → groundFromHeightField's { ok, ground } or { ok: false, error }.
 * Where the base has no ground the height is 0.
 */
export function paintedGround(core, base, strokes, b, samples) {
  const cell = Math.max(CELL, (b.x1 - b.x0) / (samples - 1), (b.z1 - b.z0) / (samples - 1));
  const nx = Math.ceil((b.x1 - b.x0) / cell) + 1, nz = Math.ceil((b.z1 - b.z0) / cell) + 1;
  const dx = (b.x1 - b.x0) / (nx - 1), dz = (b.z1 - b.z0) / (nz - 1);
  const points = new Float32Array(nx * nz * 3);
  for (let iz = 0; iz < nz; ++iz)
    for (let ix = 0; ix < nx; ++ix) points.set([b.x0 + ix * dx, 0, b.z0 + iz * dz], (iz * nx + ix) * 3);
  const hits = base.project(points, { above: PROBE_HEIGHT, below: PROBE_HEIGHT });
  const heights = new Float32Array(nx * nz);
  for (let i = 0; i < nx * nz; ++i) heights[i] = hits.hit[i] ? hits.points[i * 3 + 1] : 0;
  for (const s of strokes) {
    // Only the cells under the stroke's radius change.
    const r = s.radius;
    const ix0 = Math.max(0, Math.floor((s.x - r - b.x0) / dx)), ix1 = Math.min(nx - 1, Math.ceil((s.x + r - b.x0) / dx));
    const iz0 = Math.max(0, Math.floor((s.z - r - b.z0) / dz)), iz1 = Math.min(nz - 1, Math.ceil((s.z + r - b.z0) / dz));
    for (let iz = iz0; iz <= iz1; ++iz)
      for (let ix = ix0; ix <= ix1; ++ix)
        heights[iz * nx + ix] += s.strength * strokeFalloff(Math.hypot(b.x0 + ix * dx - s.x, b.z0 + iz * dz - s.z), r);
  }
  return groundFromHeightField(core, heights, nx, nz, b.x0, b.z0, dx, dz);
}
