// Figures of a terrain adaptation measured against its input by an independent reader: the
// identity invariant (a clip adapted onto flat ground at its file's own floor, read back through
// three.js's glTF reader, animation sampling and forward kinematics). Used by the identity test
// and by npm run bench.
import * as THREE from 'three';
import { adapt, groundFromPreset } from '../../wasm/js/terrain.mjs';
import { threeLoad } from './gltf_fixtures.mjs';

/** Joint world positions per frame, by joint name, sampled from a GLB's first animation. */
async function worldTracks(bytes, fps, frames, names) {
  const gltf = await threeLoad(bytes);
  const root = gltf.scene;
  const mixer = new THREE.AnimationMixer(root);
  mixer.clipAction(gltf.animations[0]).play();
  const nodes = names.map((n) => root.getObjectByName(THREE.PropertyBinding.sanitizeNodeName(n)));
  const out = names.map(() => []);
  const v = new THREE.Vector3();
  for (let f = 0; f < frames; f++) {
    mixer.setTime(f / fps);
    root.updateMatrixWorld(true);
    nodes.forEach((node, j) => out[j].push(node ? v.setFromMatrixPosition(node.matrixWorld).toArray() : null));
  }
  return out;
}

const median = (a) => {
  const s = [...a].sort((x, y) => x - y);
  return s.length ? s[s.length >> 1] : NaN;
};
const flexion = (u, k, a) => {
  const t = [k[0] - u[0], k[1] - u[1], k[2] - u[2]], s = [a[0] - k[0], a[1] - k[1], a[2] - k[2]];
  const c = (t[0] * s[0] + t[1] * s[1] + t[2] * s[2]) / (Math.hypot(...t) * Math.hypot(...s));
  return (Math.acos(Math.min(1, Math.max(-1, c))) * 180) / Math.PI;
};

/** Adapts clip 0 onto flat ground at y = 0 and measures the output against the untilted input. */
export async function identityFigures(core, asset) {
  const info = asset.info;
  const clip = info.clips[0];
  const start = asset.modelPositions(0);
  const ground = groundFromPreset(core, { kind: 'flat', origin: [start[0], 0, start[2]], extent: 200 }).ground;
  const r = adapt(core, asset, ground);
  ground.dispose();
  if (!r.ok) return { skipped: r.error };
  const { report } = r;
  const names = info.jointNames;
  const [tin, tout] = await Promise.all(
    [asset, r.asset].map((a) => {
      const glb = a.export('glb', 0);
      if (!glb.ok) throw new Error(glb.error);
      return worldTracks(glb.bytes, clip.fps, clip.frames, names);
    }),
  );
  r.asset.dispose();
  const { slopeX, slopeZ, pivotX, pivotZ } = report.floor;
  // An in-place cycle walks forward at the velocity the report gives (its feet then plant).
  const [vx, vy, vz] = report.forwardVelocity;
  const untilt = (p, f) => [p[0] + (vx * f) / clip.fps, p[1] - slopeX * (p[0] - pivotX) - slopeZ * (p[2] - pivotZ) + (vy * f) / clip.fps, p[2] + (vz * f) / clip.fps];
  const index = (n) => names.indexOf(n);
  const footJoints = new Set();
  for (const leg of report.legs) {
    const ankle = index(leg.ankle);
    for (let j = 0; j < names.length; j++)
      for (let p = j; p >= 0; p = info.parents[p]) if (p === ankle) footJoints.add(j);
  }
  const hip = index(report.hip);
  let joint = 0, foot = 0, footHeight = 0;
  const hipDistance = [];
  for (let f = report.firstFrame; f < clip.frames; f++)
    for (let j = 0; j < names.length; j++) {
      if (!tin[j][f] || !tout[j][f]) continue;
      const a = untilt(tin[j][f], f), b = tout[j][f];
      const d = Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
      joint = Math.max(joint, d);
      if (footJoints.has(j)) foot = Math.max(foot, d), footHeight = Math.max(footHeight, Math.abs(a[1] - b[1]));
      if (j === hip) hipDistance.push(d);
    }
  const knee = report.legs.map((leg) => {
    const [u, k, a] = [leg.upper, leg.knee, leg.ankle].map(index);
    const m = (t) => median(t[u].slice(report.firstFrame).map((_, i) => flexion(t[u][i + report.firstFrame], t[k][i + report.firstFrame], t[a][i + report.firstFrame])));
    return Math.abs(m(tout) - m(tin));
  });
  return { joint, foot, footHeight, hip: median(hipDistance), knee: Math.max(...knee), floor: report.floor, notes: report.notes };
}
