// Independent maths for checking the IK solver's output in the tests: quaternions as [x, y, z, w],
// FK over restLocal-layout arrays, swing-twist measures, and skeleton builders.

export const qmul = (a, b) => [
  a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
  a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
  a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
  a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2],
];
export const qconj = (q) => [-q[0], -q[1], -q[2], q[3]];
export const qrot = (q, v) => {
  const p = qmul(qmul(q, [v[0], v[1], v[2], 0]), qconj(q));
  return [p[0], p[1], p[2]];
};
export const qaxis = (axis, angle) => {
  const n = Math.hypot(...axis);
  const s = Math.sin(angle / 2) / n;
  return [axis[0] * s, axis[1] * s, axis[2] * s, Math.cos(angle / 2)];
};
export const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const norm = (a) => Math.hypot(a[0], a[1], a[2]);
export const normalize = (a) => {
  const n = norm(a);
  return [a[0] / n, a[1] / n, a[2] / n];
};

/** Twist angle of q about a unit axis, in [-π, π]. */
export function twistAngle(q, axis) {
  const p = dot([q[0], q[1], q[2]], axis);
  let a = 2 * Math.atan2(p, q[3]);
  if (a > Math.PI) a -= 2 * Math.PI;
  if (a < -Math.PI) a += 2 * Math.PI;
  return a;
}

export const transformAt = (arr, j) => ({
  t: [arr[j * 10], arr[j * 10 + 1], arr[j * 10 + 2]],
  q: [arr[j * 10 + 3], arr[j * 10 + 4], arr[j * 10 + 5], arr[j * 10 + 6]],
});

/** Model positions #J of [x, y, z] and rotations from local transforms (unit scale). */
export function fk(parents, local) {
  const pos = [], rot = [];
  for (let j = 0; j < parents.length; j++) {
    const { t, q } = transformAt(local, j);
    const p = parents[j];
    if (p < 0) {
      pos.push(t);
      rot.push(q);
    } else {
      const o = qrot(rot[p], t);
      pos.push([pos[p][0] + o[0], pos[p][1] + o[1], pos[p][2] + o[2]]);
      rot.push(qmul(rot[p], q));
    }
  }
  return { pos, rot };
}

/** Deterministic pseudo-random numbers in [0, 1) (mulberry32). */
export function random(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** A point uniformly in the shell rMin..rMax around the origin. */
export function randomInShell(rand, rMin, rMax) {
  for (;;) {
    const v = [rand() * 2 - 1, rand() * 2 - 1, rand() * 2 - 1];
    const n = norm(v);
    if (n > 1e-3 && n <= 1) {
      const r = rMin + (rMax - rMin) * Math.cbrt(rand());
      return v.map((x) => (x / n) * r);
    }
  }
}

/** Skeleton arrays for a chain of `joints` joints, each bone `length` along `axis` (root at origin). */
export function chain(joints, length = 1, axis = [0, 1, 0]) {
  const names = [], parents = [], rest = new Float32Array(joints * 10);
  const a = normalize(axis);
  for (let j = 0; j < joints; j++) {
    names.push(`j${j}`);
    parents.push(j - 1);
    if (j > 0) rest.set(a.map((x) => x * length), j * 10);
    rest[j * 10 + 6] = 1;
    rest.set([1, 1, 1], j * 10 + 7);
  }
  return { names, parents, restLocal: rest };
}
