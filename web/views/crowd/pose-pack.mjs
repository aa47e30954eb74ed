// An agent's adapted pose as the crowd's bone texture holds it: per frame and joint two RGBA
// texels, [x, y, z, 1] the joint's world position and [qx, qy, qz, qw] its world rotation (unit,
// scale removed). Pure functions, no three.js: the workers pack, the page reads the same layout.
export const TEXELS_PER_BONE = 2;
export const FLOATS_PER_BONE = 4 * TEXELS_PER_BONE;

/** Column-major 4×4 matrices (#J*16 floats) into `out` at float `at`, #J*8 floats. */
export function packMatrices(m, out, at) {
  for (let j = 0; j < m.length / 16; ++j) {
    const b = j * 16, o = at + j * FLOATS_PER_BONE;
    const sx = Math.sqrt(m[b] * m[b] + m[b + 1] * m[b + 1] + m[b + 2] * m[b + 2]) || 1;
    const sy = Math.sqrt(m[b + 4] * m[b + 4] + m[b + 5] * m[b + 5] + m[b + 6] * m[b + 6]) || 1;
    const sz = Math.sqrt(m[b + 8] * m[b + 8] + m[b + 9] * m[b + 9] + m[b + 10] * m[b + 10]) || 1;
    const m11 = m[b] / sx, m21 = m[b + 1] / sx, m31 = m[b + 2] / sx;
    const m12 = m[b + 4] / sy, m22 = m[b + 5] / sy, m32 = m[b + 6] / sy;
    const m13 = m[b + 8] / sz, m23 = m[b + 9] / sz, m33 = m[b + 10] / sz;
    const trace = m11 + m22 + m33;
    let x, y, z, w, s;
    if (trace > 0) {
      s = 0.5 / Math.sqrt(trace + 1);
      w = 0.25 / s; x = (m32 - m23) * s; y = (m13 - m31) * s; z = (m21 - m12) * s;
    } else if (m11 > m22 && m11 > m33) {
      s = 2 * Math.sqrt(1 + m11 - m22 - m33);
      w = (m32 - m23) / s; x = 0.25 * s; y = (m12 + m21) / s; z = (m13 + m31) / s;
    } else if (m22 > m33) {
      s = 2 * Math.sqrt(1 + m22 - m11 - m33);
      w = (m13 - m31) / s; x = (m12 + m21) / s; y = 0.25 * s; z = (m23 + m32) / s;
    } else {
      s = 2 * Math.sqrt(1 + m33 - m11 - m22);
      w = (m21 - m12) / s; x = (m13 + m31) / s; y = (m23 + m32) / s; z = 0.25 * s;
    }
    const n = Math.sqrt(x * x + y * y + z * z + w * w) || 1;
    out[o] = m[b + 12];
    out[o + 1] = m[b + 13];
    out[o + 2] = m[b + 14];
    out[o + 3] = 1;
    out[o + 4] = x / n;
    out[o + 5] = y / n;
    out[o + 6] = z / n;
    out[o + 7] = w / n;
  }
}

/** Every frame of clip `clip` of an asset (wasm/js/core.mjs) → Float32Array #frames*#J*8. */
export function packClip(asset, clip) {
  const m = asset.clipModelMatrices(clip);
  const out = new Float32Array((m.length / 16) * FLOATS_PER_BONE);
  packMatrices(m, out, 0);
  return out;
}

/**
 * The bone `j` of a packed pose at fractional frame `f` as the crowd's shader blends it: position
 * lerped, rotation nlerped (shortest way) between the two frames. → { p: [x, y, z], q: [x, y, z, w] }
 */
export function poseAt(pose, joints, frames, f, j) {
  const f0 = Math.min(frames - 1, Math.max(0, Math.floor(f))), f1 = Math.min(frames - 1, f0 + 1), t = Math.min(1, Math.max(0, f - f0));
  const a = (f0 * joints + j) * FLOATS_PER_BONE, b = (f1 * joints + j) * FLOATS_PER_BONE;
  const p = [0, 1, 2].map((k) => pose[a + k] + (pose[b + k] - pose[a + k]) * t);
  const dot = pose[a + 4] * pose[b + 4] + pose[a + 5] * pose[b + 5] + pose[a + 6] * pose[b + 6] + pose[a + 7] * pose[b + 7];
  const sign = dot < 0 ? -1 : 1;
  const q = [4, 5, 6, 7].map((k) => pose[a + k] * (1 - t) + sign * pose[b + k] * t);
  const n = Math.hypot(...q) || 1;
  return { p, q: q.map((v) => v / n) };
}
