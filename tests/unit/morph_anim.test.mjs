// Morph-weight animation (issue 5 item 7): the Poisson pre-roll GLB holds frame 0, one morph
// target per later frame and a one-hot weights animation. Checked with the Khronos validator,
// three.js (played by its AnimationMixer) against the OBJ sequence, and the core's re-import.
import { describe, expect, it } from 'vitest';
import { AnimationMixer, LoopOnce } from 'three';
import { validateBytes } from 'gltf-validator';
import { loadCore } from '../../wasm/js/core.mjs';
import { createPreroll, makeTube } from '../../wasm/js/preroll.mjs';
import { threeLoad, unpackGltf } from './gltf_fixtures.mjs';
import { bboxDiagonal, maxDistance } from './geometry.mjs';

const core = await loadCore();
const N = 12;
const FPS = 24;

const tube = makeTube(core, { bend: 120, twist: 90 });
const made = createPreroll(core, { neutral: tube.positions, triangles: tube.triangles, target: tube.target, frames: N, align: 'none' });
if (!made.ok) throw new Error(made.error);
const preroll = made.preroll;
const glb = preroll.exportGlb('poisson', 'preroll', FPS);

function load(bytes, name) {
  const r = core.loadAsset(bytes, name);
  if (!r.ok) throw new Error(r.error);
  return r.asset;
}

// Frame k as the OBJ sequence writes it, read back by the core's OBJ importer.
function objFrame(k) {
  const o = preroll.exportObj(k, 'poisson', `frame${k}`);
  expect(o.ok).toBe(true);
  const a = load(o.bytes, `frame${k}.obj`);
  const p = a.mesh(0).positions;
  a.dispose();
  return p;
}



// base + sum_t weights[t] * deltas[t], #V*3.
function blend(base, deltas, weights) {
  const out = Float64Array.from(base);
  weights.forEach((w, t) => {
    if (w !== 0) for (let i = 0; i < out.length; i++) out[i] += w * deltas[t][i];
  });
  return out;
}

describe('pre-roll GLB with a morph-weight animation', () => {
  it('has glb bytes', () => expect(glb.ok).toBe(true));

  it('passes the Khronos validator with no errors, with a weights channel of keys x targets outputs', async () => {
    const report = await validateBytes(glb.bytes, { maxIssues: 50 });
    expect(report.issues.messages.filter((m) => m.severity === 0)).toEqual([]);
    expect(report.issues.numErrors).toBe(0);
    const { json } = unpackGltf(glb.bytes);
    expect(json.animations.length).toBe(1);
    const [channel] = json.animations[0].channels;
    expect(json.animations[0].channels.length).toBe(1);
    expect(channel.target.path).toBe('weights');
    expect(json.nodes[channel.target.node].mesh).toBe(0);
    const sampler = json.animations[0].samplers[channel.sampler];
    expect(json.accessors[sampler.input].count).toBe(N + 1);
    expect(json.accessors[sampler.output].count).toBe((N + 1) * N);
    expect(json.meshes[0].primitives[0].targets.length).toBe(N);
  });

  it('plays in three.js: one clip of N / fps seconds whose frame k is the OBJ sequence frame k', async () => {
    const gltf = await threeLoad(glb.bytes);
    expect(gltf.animations.length).toBe(1);
    const clip = gltf.animations[0];
    expect(clip.duration).toBeCloseTo(N / FPS, 6);
    expect(clip.tracks.length).toBe(1);
    expect(clip.tracks[0].name.endsWith('.morphTargetInfluences')).toBe(true);
    expect(clip.tracks[0].values.length).toBe((N + 1) * N);
    let mesh = null;
    gltf.scene.traverse((o) => (o.isMesh ? (mesh = o) : null));
    expect(mesh.morphTargetInfluences.length).toBe(N);
    const geometry = mesh.geometry;
    expect(geometry.morphTargetsRelative).toBe(true);
    const base = geometry.attributes.position.array;
    const deltas = geometry.morphAttributes.position.map((a) => a.array);
    const mixer = new AnimationMixer(gltf.scene);
    const action = mixer.clipAction(clip);
    action.setLoop(LoopOnce, 1); // a repeating action wraps to frame 0 at N / fps
    action.clampWhenFinished = true;
    action.play();
    const diag = bboxDiagonal(objFrame(N));
    let worst = 0;
    for (let k = 0; k <= N; k++) {
      mixer.setTime(k / FPS);
      const w = mesh.morphTargetInfluences;
      for (let t = 0; t < N; t++) expect(w[t]).toBeCloseTo(t === k - 1 ? 1 : 0, 5);
      worst = Math.max(worst, maxDistance(blend(base, deltas, Array.from(w)), objFrame(k)));
    }
    expect(worst).toBeLessThan(1e-5 * diag);
  });

  it('re-imports to the same one-hot weights, targets and frames, and exports them again unchanged', () => {
    const a = load(glb.bytes, 'preroll.glb');
    const [info] = a.info.clips;
    expect(info.fps).toBeCloseTo(FPS, 4);
    expect(info.frames).toBe(N + 1);
    expect(info.morphWeights.length).toBe(1);
    const mw = info.morphWeights[0];
    expect(mw.mesh).toBe(0);
    expect(mw.targets).toBe(N);
    let worst = 0;
    for (let f = 0; f <= N; f++)
      for (let t = 0; t < N; t++) worst = Math.max(worst, Math.abs(mw.weights[f * N + t] - (t === f - 1 ? 1 : 0)));
    expect(worst).toBeLessThan(1e-6);
    const m = a.mesh(0);
    const diag = bboxDiagonal(objFrame(N));
    const deltas = m.morphTargets.map((t) => t.deltas);
    let shape = 0;
    for (let k = 0; k <= N; k++)
      shape = Math.max(shape, maxDistance(blend(m.positions, deltas, Array.from(mw.weights.subarray(k * N, (k + 1) * N))), objFrame(k)));
    expect(shape).toBeLessThan(1e-5 * diag);
    // Second trip: the core's own export of the imported asset keeps the weights.
    const again = a.export('glb');
    a.dispose();
    expect(again.ok).toBe(true);
    const b = load(again.bytes, 'again.glb');
    const mw2 = b.info.clips[0].morphWeights[0];
    b.dispose();
    expect(Array.from(mw2.weights)).toEqual(Array.from(mw.weights));
  });

  it('refuses a non-positive fps with an error value', () => {
    const r = preroll.exportGlb('poisson', 'preroll', 0);
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(/fps/);
  });
});
