// Where an edit changed the crowd's ground, so that only the agents whose paths cross the change
// are adapted again. The change is a grid of cells over the crowd's bounds: a cell changed when
// the two grounds' heights differ at its centre, or when a brush stroke that is not in both
// stroke lists (from the first difference on) covers it.
const CELL = 0.1; // m: finer than a stair's tread, the smallest feature a slider moves
const MAX_CELLS = 250_000; // the grid coarsens on a larger crowd
const PROBE = 50; // m above and below y = 0 the height samples look
const SAME_HEIGHT = 1e-4; // m

/** The cells of bounds b: { x0, z0, cell, nx, nz }. */
function gridOf(b) {
  const w = b.x1 - b.x0, d = b.z1 - b.z0;
  const cell = Math.max(CELL, Math.sqrt((w * d) / MAX_CELLS));
  return { x0: b.x0, z0: b.z0, cell, nx: Math.max(1, Math.ceil(w / cell)), nz: Math.max(1, Math.ceil(d / cell)) };
}

/** Strokes of the two lists from their first difference on: what the edit touched. */
export function strokesChanged(before, after) {
  let k = 0;
  const same = (a, b) => a.x === b.x && a.z === b.z && a.radius === b.radius && a.strength === b.strength && a.mode === b.mode;
  while (k < before.length && k < after.length && same(before[k], after[k])) ++k;
  return [...before.slice(k), ...after.slice(k)];
}

/**
 * before, after: Grounds (wasm/js/terrain.mjs) or null (compare the strokes only); b: the crowd's
 * xz bounds; strokes: the changed strokes. Returns { crosses(box) → bool, cells } where box is
 * { x0, x1, z0, z1 } and cells counts the changed cells.
 */
export function groundChange(before, after, b, strokes) {
  const g = gridOf(b), n = g.nx * g.nz;
  const changed = new Uint8Array(n);
  if (before && after) {
    const points = new Float32Array(n * 3);
    for (let k = 0; k < n; ++k) {
      points[k * 3] = g.x0 + ((k % g.nx) + 0.5) * g.cell;
      points[k * 3 + 2] = g.z0 + (Math.floor(k / g.nx) + 0.5) * g.cell;
    }
    const window = { above: PROBE, below: PROBE };
    const p = before.project(points, window), q = after.project(points, window);
    for (let k = 0; k < n; ++k) if (p.hit[k] !== q.hit[k] || (p.hit[k] && Math.abs(p.points[k * 3 + 1] - q.points[k * 3 + 1]) > SAME_HEIGHT)) changed[k] = 1;
  }
  for (const s of strokes) {
    const i0 = Math.max(0, Math.floor((s.x - s.radius - g.x0) / g.cell)), i1 = Math.min(g.nx - 1, Math.floor((s.x + s.radius - g.x0) / g.cell));
    const j0 = Math.max(0, Math.floor((s.z - s.radius - g.z0) / g.cell)), j1 = Math.min(g.nz - 1, Math.floor((s.z + s.radius - g.z0) / g.cell));
    for (let j = j0; j <= j1; ++j) for (let i = i0; i <= i1; ++i) changed[j * g.nx + i] = 1;
  }
  // A summed-area table: any box asks four numbers.
  const sum = new Int32Array((g.nx + 1) * (g.nz + 1));
  let cells = 0;
  for (let j = 0; j < g.nz; ++j)
    for (let i = 0; i < g.nx; ++i) {
      cells += changed[j * g.nx + i];
      sum[(j + 1) * (g.nx + 1) + i + 1] = changed[j * g.nx + i] + sum[j * (g.nx + 1) + i + 1] + sum[(j + 1) * (g.nx + 1) + i] - sum[j * (g.nx + 1) + i];
    }
  const at = (i, j) => sum[j * (g.nx + 1) + i];
  return {
    cells,
    crosses({ x0, x1, z0, z1 }) {
      const i0 = Math.max(0, Math.floor((x0 - g.x0) / g.cell)), i1 = Math.min(g.nx, Math.floor((x1 - g.x0) / g.cell) + 1);
      const j0 = Math.max(0, Math.floor((z0 - g.z0) / g.cell)), j1 = Math.min(g.nz, Math.floor((z1 - g.z0) / g.cell) + 1);
      if (i0 >= i1 || j0 >= j1) return false;
      return at(i1, j1) - at(i0, j1) - at(i1, j0) + at(i0, j0) > 0;
    },
  };
}
