// One worker of the crowd pool: loads its own core, the clip and the crowd's ground once ('setup'),
// then per 'agent' message places the clip (the core's placeClip, as `rigless adapt --agents`
// does), adapts it and posts its bones in world space. Nothing here blocks the page; the pool
// cancels a run by terminating the workers.
//
// → { type: 'setup', source: { sample } | { bytes, name }, clip, terrain, params, placed, bounds,
//     mesh: { positions, indices } | null }
// ← { type: 'ready' } | { type: 'error', error }
// → { type: 'agent', index, agent }
// ← { type: 'agent', index, pose: Float32Array #frames*#J*8 (world, pose-pack.mjs), metrics, ms } | { type: 'failed', index, error }
import { loadCore } from '../../../wasm/js/core.mjs';
import { placeClip } from '../../../wasm/js/crowd/place.mjs';
import { adapt, analyse, groundFromAsset } from '../../../wasm/js/terrain.mjs';
import { WORKER_SAMPLES, crowdGround } from './ground.mjs';
import { packClip } from './pose-pack.mjs';

let job = null; // { core, asset, clip, params, tags, ground }

/** A triangle mesh as OBJ text: how a loaded ground reaches the worker's core. */
function meshObj({ positions, indices }) {
  const lines = [];
  for (let i = 0; i < positions.length; i += 3) lines.push(`v ${positions[i]} ${positions[i + 1]} ${positions[i + 2]}`);
  for (let i = 0; i < indices.length; i += 3) lines.push(`f ${indices[i] + 1} ${indices[i + 1] + 1} ${indices[i + 2] + 1}`);
  return new TextEncoder().encode(lines.join('\n'));
}

async function setup(m) {
  const core = await loadCore();
  const loaded = m.source.sample ? core.sample(m.source.sample) : core.loadAsset(m.source.bytes, m.source.name);
  if (!loaded.ok) return loaded;
  const asset = loaded.asset;
  // The state keeps manual tags by foot joint name; the core takes them by point index.
  let tags = [];
  if (m.terrain.tags.length) {
    const an = analyse(core, asset, { clip: m.clip, params: m.params });
    const index = new Map((an.ok ? an.points : []).map((p, i) => [p.name, i]));
    tags = m.terrain.tags.filter((t) => index.has(t.point)).map((t) => ({ ...t, point: index.get(t.point) }));
  }
  let meshGround = null;
  if (m.mesh) {
    const g = core.loadAsset(meshObj(m.mesh), 'ground.obj');
    if (!g.ok) return g;
    const r = groundFromAsset(core, g.asset, m.terrain.meshName || 'ground');
    g.asset.dispose();
    if (!r.ok) return r;
    meshGround = r.ground;
  }
  const ground = crowdGround(core, m.terrain, m.placed, m.bounds, meshGround, WORKER_SAMPLES);
  if (!ground.ok) return ground;
  job = { core, asset, clip: m.clip, params: m.params, tags, ground: ground.ground };
  return { ok: true };
}

/** The offset is the drawing's (draw.mjs): the adapted clips all keep the input's frames. */
function runAgent(index, { position: [x, z], heading }) {
  const t0 = performance.now();
  const { core, asset, clip, params, tags, ground } = job;
  const placed = placeClip(core, asset, { clip, x, z, heading });
  if (!placed.ok) return { type: 'failed', index, error: placed.error };
  const r = adapt(core, placed.asset, ground, { params, tags });
  placed.asset.dispose();
  if (!r.ok) return { type: 'failed', index, error: r.error };
  const pose = packClip(r.asset, 0);
  r.asset.dispose();
  const { maxSink, maxDrift } = r.report.metrics;
  return { type: 'agent', index, pose, metrics: { maxSink, maxDrift }, ms: performance.now() - t0 };
}

let settingUp = Promise.resolve(); // agents posted while the setup loads wait for it

self.onmessage = async ({ data: m }) => {
  if (m.type === 'setup') {
    settingUp = setup(m).catch((e) => ({ ok: false, error: String(e?.message ?? e) }));
    const r = await settingUp;
    self.postMessage(r.ok ? { type: 'ready' } : { type: 'error', error: r.error });
  } else if (m.type === 'agent') {
    await settingUp;
    const out = job ? runAgent(m.index, m.agent) : { type: 'failed', index: m.index, error: 'the worker was not set up' };
    self.postMessage(out, out.pose ? [out.pose.buffer] : []);
  }
};
