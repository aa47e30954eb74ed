// Shared ground truth for the auto-rig tests: the rigs that come with the real characters.
import { readFileSync } from 'node:fs';
import { dataPath, readData } from './data.mjs';
import { bboxDiagonal } from './geometry.mjs';
export { bboxDiagonal };

/** CMU joints the quality bar of issue 6 is measured on. */
export const MATCHED = ['lfemur', 'rfemur', 'ltibia', 'rtibia', 'lfoot', 'rfoot', 'lhumerus', 'rhumerus',
  'lradius', 'rradius', 'lwrist', 'rwrist', 'lowerneck', 'head'];

/** MakeHuman bone whose head is the CMU joint. */
const MAKEHUMAN = {
  lfemur: 'upperleg01.L', rfemur: 'upperleg01.R', ltibia: 'lowerleg01.L', rtibia: 'lowerleg01.R',
  lfoot: 'foot.L', rfoot: 'foot.R', lhumerus: 'upperarm01.L', rhumerus: 'upperarm01.R',
  lradius: 'lowerarm01.L', rradius: 'lowerarm01.R', lwrist: 'wrist.L', rwrist: 'wrist.R',
  lowerneck: 'neck01', head: 'head',
};

/** glTF joint at the CMU joint, per character. */
export const GLTF_JOINTS = {
  'gltf/CesiumMan.glb': {
    lfemur: 'leg_joint_L_1', rfemur: 'leg_joint_R_1', ltibia: 'leg_joint_L_2', rtibia: 'leg_joint_R_2',
    lfoot: 'leg_joint_L_3', rfoot: 'leg_joint_R_3', lhumerus: 'Skeleton_arm_joint_L__4_',
    rhumerus: 'Skeleton_arm_joint_R', lradius: 'Skeleton_arm_joint_L__3_', rradius: 'Skeleton_arm_joint_R__2_',
    lwrist: 'Skeleton_arm_joint_L__2_', rwrist: 'Skeleton_arm_joint_R__3_', lowerneck: 'Skeleton_neck_joint_1',
    head: 'Skeleton_neck_joint_2',
  },
  'gltf/RiggedFigure.glb': {
    lfemur: 'leg_joint_L_1', rfemur: 'leg_joint_R_1', ltibia: 'leg_joint_L_2', rtibia: 'leg_joint_R_2',
    lfoot: 'leg_joint_L_3', rfoot: 'leg_joint_R_3', lhumerus: 'arm_joint_L_1', rhumerus: 'arm_joint_R_1',
    lradius: 'arm_joint_L_2', rradius: 'arm_joint_R_2', lwrist: 'arm_joint_L_3', rwrist: 'arm_joint_R_3',
    lowerneck: 'neck_joint_1', head: 'neck_joint_2',
  },
};

/** Every `v` line of the MakeHuman OBJ (the mhskel's vertex indices refer to these). */
export function makehumanVertices() {
  const out = [];
  for (const line of readFileSync(dataPath('meshes/makehuman_base.obj'), 'utf8').split('\n'))
    if (line.startsWith('v ')) out.push(line.trim().split(/\s+/).slice(1, 4).map(Number));
  return out;
}

/** CMU joint -> [x, y, z]: the mhskel joint (centre of its vertex list) on the given vertices. */
export function makehumanJoints(vertexAt) {
  const skel = JSON.parse(new TextDecoder().decode(readData('meshes/makehuman_default.mhskel')));
  const out = {};
  for (const [cmu, bone] of Object.entries(MAKEHUMAN)) {
    const list = skel.joints[skel.bones[bone].head];
    const p = [0, 0, 0];
    for (const v of list) {
      const q = vertexAt(v);
      for (let k = 0; k < 3; k++) p[k] += q[k] / list.length;
    }
    out[cmu] = p;
  }
  return out;
}

/** Column-major 4x4 product a * b. */
export function mul4(a, b) {
  const out = new Float32Array(16);
  for (let c = 0; c < 4; c++)
    for (let r = 0; r < 4; r++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = s;
    }
  return out;
}

/** Translation of the inverse of an affine column-major 4x4 (a joint's bind position from its inverse bind). */
export function inverseTranslation(m) {
  const a = [[m[0], m[4], m[8]], [m[1], m[5], m[9]], [m[2], m[6], m[10]]];
  const t = [m[12], m[13], m[14]];
  const det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
    a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  const inv = [
    [a[1][1] * a[2][2] - a[1][2] * a[2][1], a[0][2] * a[2][1] - a[0][1] * a[2][2], a[0][1] * a[1][2] - a[0][2] * a[1][1]],
    [a[1][2] * a[2][0] - a[1][0] * a[2][2], a[0][0] * a[2][2] - a[0][2] * a[2][0], a[0][2] * a[1][0] - a[0][0] * a[1][2]],
    [a[1][0] * a[2][1] - a[1][1] * a[2][0], a[0][1] * a[2][0] - a[0][0] * a[2][1], a[0][0] * a[1][1] - a[0][1] * a[1][0]],
  ];
  return [0, 1, 2].map((i) => -(inv[i][0] * t[0] + inv[i][1] * t[1] + inv[i][2] * t[2]) / det);
}

/** Joint position errors over MATCHED as fractions of `height`: { mean, max, worst }. */
export function jointErrors(skeleton, truth, height, positions = skeleton.positions) {
  let sum = 0;
  let max = 0;
  let worst = '';
  for (const name of MATCHED) {
    const j = skeleton.names.indexOf(name);
    const e = Math.hypot(...truth[name].map((v, k) => v - positions[3 * j + k])) / height;
    sum += e;
    if (e > max) [max, worst] = [e, name];
  }
  return { mean: sum / MATCHED.length, max, worst };
}

/** Worst left/right mismatch of the skeleton mirrored across its own left axis, as a fraction of its height. */
export function asymmetry(skeleton) {
  const { names, positions, left, height } = skeleton;
  const at = (j) => [positions[3 * j], positions[3 * j + 1], positions[3 * j + 2]];
  const root = at(0);
  let worst = 0;
  names.forEach((n, j) => {
    if (!/^l/.test(n) || n === 'lowerback' || n === 'lowerneck') return;
    const m = names.indexOf(`r${n.slice(1)}`);
    const p = at(j).map((v, k) => v - root[k]);
    const q = at(m).map((v, k) => v - root[k]);
    const d = q[0] * left[0] + q[1] * left[1] + q[2] * left[2];
    const mirrored = q.map((v, k) => v - 2 * d * left[k]);
    worst = Math.max(worst, Math.hypot(...p.map((v, k) => v - mirrored[k])) / height);
  });
  return worst;
}

/** Mean distance between two #V*3 position arrays. */
export function meanDistance(a, b) {
  let s = 0;
  for (let i = 0; i < a.length; i += 3) s += Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]);
  return s / (a.length / 3);
}


/**
 * A T-pose of the MakeHuman body made with MakeHuman's own skeleton, independent of the auto-rig:
 * each vertex goes with its nearest mhskel bone (segment distance); vertices of the arm chain
 * (upper arm to fingertips) turn about the mhskel shoulder joint (upperarm01 head) so that the
 * shoulder-to-elbow line is horizontal, blended in over the first half of upperarm01 so the
 * shoulder stays whole. positions  #V*3 body mesh (any vertex order) → { positions, truth } with
 * truth the MATCHED joints (makehumanJoints) with elbows and wrists turned the same way.
 */
export function makehumanTPose(positions, all = makehumanVertices()) {
  const skel = JSON.parse(new TextDecoder().decode(readData('meshes/makehuman_default.mhskel')));
  const centre = (joint) => {
    const list = skel.joints[joint];
    const p = [0, 0, 0];
    for (const v of list) for (let k = 0; k < 3; k++) p[k] += all[v][k] / list.length;
    return p;
  };
  const bones = Object.entries(skel.bones).map(([name, b]) => ({ name, a: centre(b.head), b: centre(b.tail) }));
  const truth = makehumanJoints((v) => all[v]);
  const out = Float32Array.from(positions);
  const turns = {};
  for (const side of ['L', 'R']) {
    const s = centre(skel.bones[`upperarm01.${side}`].head);
    const e = centre(skel.bones[`lowerarm01.${side}`].head);
    const sign = Math.sign(s[0]); // rotation about +Z raises an arm on +X
    turns[side] = { s, e, angle: -sign * Math.atan2(e[1] - s[1], Math.abs(e[0] - s[0])), sign };
  }
  const arm = /^(upperarm|lowerarm|wrist|finger|metacarpal)/;
  const upper = {};
  for (const side of ['L', 'R']) upper[side] = bones.find((b) => b.name === `upperarm01.${side}`);
  const segment = (p, a, b) => {
    const d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    const len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const t = Math.min(1, Math.max(0, ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1] + (p[2] - a[2]) * d[2]) / Math.max(len2, 1e-20)));
    return { t, d: Math.hypot(p[0] - a[0] - t * d[0], p[1] - a[1] - t * d[1], p[2] - a[2] - t * d[2]) };
  };
  const turn = (p, s, angle) => {
    const [c, n] = [Math.cos(angle), Math.sin(angle)];
    return [s[0] + c * (p[0] - s[0]) - n * (p[1] - s[1]), s[1] + n * (p[0] - s[0]) + c * (p[1] - s[1]), p[2]];
  };
  for (let v = 0; v < positions.length / 3; v++) {
    const p = [positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]];
    let best = Infinity;
    let nearest = null;
    for (const b of bones) {
      const { d } = segment(p, b.a, b.b);
      if (d < best) [best, nearest] = [d, b];
    }
    const side = nearest.name.slice(-1);
    if (!arm.test(nearest.name) || !(side in turns)) continue;
    let w = 1;
    if (nearest === upper[side]) {
      const x = Math.min(1, segment(p, nearest.a, nearest.b).t / 0.5);
      w = x * x * (3 - 2 * x);
    }
    out.set(turn(p, turns[side].s, w * turns[side].angle), 3 * v);
  }
  for (const side of ['L', 'R'])
    for (const n of [`${side.toLowerCase()}radius`, `${side.toLowerCase()}wrist`]) truth[n] = turn(truth[n], turns[side].s, turns[side].angle);
  return { positions: out, truth };
}
