// The pre-roll figures for a sequence the core's Preroll does not measure (the rig route's meshes),
// defined as the core's (src/preroll/area_deviation, enclosed_volume, preroll_sequence): per-face
// relative area deviation against the linear interpolation of each face's area between the two
// ends, its 95th percentile pooled over the in-between frames, and the enclosed-volume deviation.
// positions: Float32Array #V*3; triangles: Uint32Array #F*3.

/** Float64Array #F of triangle areas. */
export function faceAreas(positions, triangles) {
  const A = new Float64Array(triangles.length / 3);
  for (let f = 0; f < A.length; f++) {
    const a = 3 * triangles[3 * f], b = 3 * triangles[3 * f + 1], c = 3 * triangles[3 * f + 2];
    const ux = positions[b] - positions[a], uy = positions[b + 1] - positions[a + 1], uz = positions[b + 2] - positions[a + 2];
    const vx = positions[c] - positions[a], vy = positions[c + 1] - positions[a + 1], vz = positions[c + 2] - positions[a + 2];
    A[f] = 0.5 * Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
  }
  return A;
}

/** Signed enclosed volume (outward faces positive), relative to the centroid as the core does. */
export function enclosedVolume(positions, triangles) {
  const n = positions.length / 3;
  if (!n) return 0;
  const o = [0, 0, 0];
  for (let i = 0; i < positions.length; i++) o[i % 3] += positions[i] / n;
  let six = 0;
  for (let f = 0; f < triangles.length; f += 3) {
    const [a, b, c] = [0, 1, 2].map((k) => 3 * triangles[f + k]);
    const ax = positions[a] - o[0], ay = positions[a + 1] - o[1], az = positions[a + 2] - o[2];
    const bx = positions[b] - o[0], by = positions[b + 1] - o[1], bz = positions[b + 2] - o[2];
    const cx = positions[c] - o[0], cy = positions[c + 1] - o[1], cz = positions[c + 2] - o[2];
    six += ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);
  }
  return six / 6;
}

/** The q-quantile as the core takes it: the ceil(q n)-th smallest value. */
export function quantile(values, q) {
  if (!values.length) return 0;
  const sorted = Float64Array.from(values).sort();
  return sorted[Math.min(values.length - 1, Math.max(0, Math.ceil(q * values.length) - 1))];
}

/**
 * Figures of a sequence meshes[0..N] whose progress from meshes[0] to meshes[N] is t(f) in [0, 1]
 * (frames with t = 0 or 1 are ends, not in-between frames).
 * → { faceDeviation: [Float32Array #F per frame], frameP95: [per frame], areaP95 (pooled over the
 *   in-between frames), volumeDeviationMax }.
 */
export function sequenceFigures(meshes, triangles, t) {
  const first = faceAreas(meshes[0], triangles);
  const last = faceAreas(meshes.at(-1), triangles);
  const v0 = enclosedVolume(meshes[0], triangles);
  const v1 = enclosedVolume(meshes.at(-1), triangles);
  const pooled = [];
  const faceDeviation = [];
  const frameP95 = [];
  let volumeDeviationMax = 0;
  meshes.forEach((m, f) => {
    const u = t(f);
    const A = faceAreas(m, triangles);
    const d = new Float32Array(A.length);
    for (let k = 0; k < A.length; k++) {
      const ref = (1 - u) * first[k] + u * last[k];
      d[k] = ref > 0 ? Math.abs(A[k] - ref) / ref : 0;
    }
    faceDeviation.push(d);
    frameP95.push(quantile(d, 0.95));
    if (u <= 0 || u >= 1) return;
    for (const x of d) pooled.push(x);
    const ref = (1 - u) * v0 + u * v1;
    if (Math.abs(ref) > 0) volumeDeviationMax = Math.max(volumeDeviationMax, Math.abs(enclosedVolume(m, triangles) - ref) / Math.abs(ref));
  });
  return { faceDeviation, frameP95, areaP95: quantile(pooled, 0.95), volumeDeviationMax };
}
