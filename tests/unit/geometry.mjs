// Measures on flat #V*3 position arrays shared by the geometry tests.

/** Bounding-box diagonal of #V*3 positions. */
export function bboxDiagonal(p) {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i += 3)
    for (let k = 0; k < 3; k++) {
      lo[k] = Math.min(lo[k], p[i + k]);
      hi[k] = Math.max(hi[k], p[i + k]);
    }
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

/** Largest distance between corresponding vertices of two #V*3 arrays. */
export function maxDistance(a, b) {
  let worst = 0;
  for (let i = 0; i < a.length; i += 3) worst = Math.max(worst, Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]));
  return worst;
}

/** Linear blend skinning of an asset's mesh at a clip frame with the core's own model matrices → [[x, y, z]]. */
export function skinnedPoints(asset, meshIndex, clip, frame) {
  const m = asset.mesh(meshIndex);
  const model = asset.modelMatrices(clip, frame);
  const out = [];
  for (let v = 0; v < m.positions.length / 3; v++) {
    const p = [...m.positions.subarray(3 * v, 3 * v + 3), 1];
    const q = [0, 0, 0];
    for (let k = 0; k < 4; k++) {
      const w = m.skinWeights[4 * v + k], j = m.skinJoints[4 * v + k];
      if (!w) continue;
      const local = [0, 1, 2, 3].map((r) => [0, 1, 2, 3].reduce((s, c) => s + m.inverseBind[16 * j + 4 * c + r] * p[c], 0));
      for (let r = 0; r < 3; r++) q[r] += w * [0, 1, 2, 3].reduce((s, c) => s + model[16 * j + 4 * c + r] * local[c], 0);
    }
    out.push(q);
  }
  return out;
}
