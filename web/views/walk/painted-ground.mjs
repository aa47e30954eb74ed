// A ground plus brush strokes, resampled as a height field. Core calls only, no three.js, so the
// crowd's workers build the same ground as the walk view.
import { groundFromHeightField } from '../../../wasm/js/terrain.mjs';
import { strokeFalloff } from './terrain-state.mjs';

const CELL = 0.05; // finest height field spacing (m)
const PROBE_HEIGHT = 50; // rays sampling the base start this far above and end this far below y = 0
const SMOOTH_WINDOW = 0.25; // a smooth stroke's local average is over this fraction of its radius each side

/** Height of the #nx*#nz field h (spacing dx, dz from x0, z0) at (x, z), bilinear, clamped to the field. */
function heightAt(h, nx, nz, x0, z0, dx, dz, x, z) {
  const u = Math.min(nx - 1, Math.max(0, (x - x0) / dx)), v = Math.min(nz - 1, Math.max(0, (z - z0) / dz));
  const i = Math.min(nx - 2, Math.floor(u)), j = Math.min(nz - 2, Math.floor(v));
  const fu = u - i, fv = v - j, at = (a, b) => h[b * nx + a];
  return (1 - fv) * ((1 - fu) * at(i, j) + fu * at(i + 1, j)) + fv * ((1 - fu) * at(i, j + 1) + fu * at(i + 1, j + 1));
}

/**
 * Applies one stroke to the #nx*#nz heights in place. Modes: none (additive: + strength × falloff),
 * 'flatten' (toward the height at the centre, by falloff × strength), 'smooth' (toward the mean
 * over a box of SMOOTH_WINDOW × radius each side, by falloff × strength). Flatten and smooth read
 * the heights as they were before this stroke, so a stroke's result does not depend on cell order.
 */
function applyStroke(h, nx, nz, x0, z0, dx, dz, s) {
  // Only the cells under the stroke's radius change.
  const r = s.radius;
  const ix0 = Math.max(0, Math.floor((s.x - r - x0) / dx)), ix1 = Math.min(nx - 1, Math.ceil((s.x + r - x0) / dx));
  const iz0 = Math.max(0, Math.floor((s.z - r - z0) / dz)), iz1 = Math.min(nz - 1, Math.ceil((s.z + r - z0) / dz));
  if (ix0 > ix1 || iz0 > iz1) return;
  const weight = (ix, iz) => strokeFalloff(Math.hypot(x0 + ix * dx - s.x, z0 + iz * dz - s.z), r);
  if (!s.mode) {
    for (let iz = iz0; iz <= iz1; ++iz) for (let ix = ix0; ix <= ix1; ++ix) h[iz * nx + ix] += s.strength * weight(ix, iz);
    return;
  }
  let target;
  if (s.mode === 'flatten') {
    const centre = heightAt(h, nx, nz, x0, z0, dx, dz, s.x, s.z);
    target = () => centre;
  } else {
    // Box means from a summed-area table over the stroke's cells plus the window.
    const kx = Math.max(1, Math.round((SMOOTH_WINDOW * r) / dx)), kz = Math.max(1, Math.round((SMOOTH_WINDOW * r) / dz));
    const ax = Math.max(0, ix0 - kx), bx = Math.min(nx - 1, ix1 + kx), az = Math.max(0, iz0 - kz), bz = Math.min(nz - 1, iz1 + kz);
    const w = bx - ax + 2;
    const sat = new Float64Array(w * (bz - az + 2)); // sat[(j+1)*w + i+1] = sum over [ax, ax+i] × [az, az+j]
    for (let j = 0; j <= bz - az; ++j)
      for (let i = 0; i <= bx - ax; ++i)
        sat[(j + 1) * w + i + 1] = h[(az + j) * nx + ax + i] + sat[j * w + i + 1] + sat[(j + 1) * w + i] - sat[j * w + i];
    target = (ix, iz) => {
      const i0 = Math.max(ax, ix - kx) - ax, i1 = Math.min(bx, ix + kx) - ax + 1;
      const j0 = Math.max(az, iz - kz) - az, j1 = Math.min(bz, iz + kz) - az + 1;
      return (sat[j1 * w + i1] - sat[j0 * w + i1] - sat[j1 * w + i0] + sat[j0 * w + i0]) / ((i1 - i0) * (j1 - j0));
    };
  }
  const next = [];
  for (let iz = iz0; iz <= iz1; ++iz)
    for (let ix = ix0; ix <= ix1; ++ix) {
      const i = iz * nx + ix;
      next.push(h[i] + (target(ix, iz) - h[i]) * s.strength * weight(ix, iz));
    }
  let k = 0;
  for (let iz = iz0; iz <= iz1; ++iz) for (let ix = ix0; ix <= ix1; ++ix) h[iz * nx + ix] = next[k++];
}

/**
 * `base` (a Ground) plus `strokes` applied in order, sampled over the xz bounds b = { x0, x1, z0, z1 }
 * with at most `samples` points a side → groundFromHeightField's { ok, ground } or { ok: false, error }.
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
  for (const s of strokes) applyStroke(heights, nx, nz, b.x0, b.z0, dx, dz, s);
  return groundFromHeightField(core, heights, nx, nz, b.x0, b.z0, dx, dz);
}
