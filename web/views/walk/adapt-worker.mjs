// The walk view's adapt in a Web Worker (adapt-client.mjs posts to it): its own core, the clip and
// the loaded ground file kept between jobs (loaded again only when their key changes), then per
// job adapt-job.mjs's adaptWalk, the page's own code path.
//
// → { id, source: { key, sample } | { key, bytes, name }, mesh: { key, bytes, name } | null, clip, terrain, params }
// → { prepare: true, source }: only loads the clip (and the core), so the first edit does not wait for them
// ← { id, type: 'progress', stage } … then { id, type: 'done', glb, report, groundMesh } | { id, type: 'failed', error }
import { loadCore } from '../../../wasm/js/core.mjs';
import { groundFromAsset } from '../../../wasm/js/terrain.mjs';
import { adaptWalk } from './adapt-job.mjs';

const corePromise = loadCore();
const kept = { source: { key: null, asset: null }, mesh: { key: null, ground: null } };

/** The clip's asset for `source`, loaded once per key → { ok, asset } or { ok: false, error }. */
function sourceAsset(core, source) {
  if (kept.source.key === source.key) return { ok: true, asset: kept.source.asset };
  kept.source.asset?.dispose();
  kept.source = { key: null, asset: null };
  const r = source.sample ? core.sample(source.sample) : core.loadAsset(source.bytes, source.name);
  if (r.ok) kept.source = { key: source.key, asset: r.asset };
  return r;
}

/** The loaded ground file as a ground, once per key → { ok, ground } (null without one). */
function meshGround(core, mesh) {
  if (!mesh) return { ok: true, ground: null };
  if (kept.mesh.key === mesh.key) return { ok: true, ground: kept.mesh.ground };
  kept.mesh.ground?.dispose();
  kept.mesh = { key: null, ground: null };
  const loaded = core.loadAsset(mesh.bytes, mesh.name);
  if (!loaded.ok) return loaded;
  const r = groundFromAsset(core, loaded.asset, mesh.name);
  loaded.asset.dispose();
  if (r.ok) kept.mesh = { key: mesh.key, ground: r.ground };
  return r;
}

async function run(m) {
  const core = await corePromise;
  const src = sourceAsset(core, m.source);
  if (!src.ok) return { ok: false, error: `The clip could not be loaded in the worker: ${src.error}` };
  const g = meshGround(core, m.mesh);
  if (!g.ok) return { ok: false, error: `Ground ${m.mesh.name}: ${g.error}` };
  return adaptWalk(core, src.asset, m, g.ground, (stage) => self.postMessage({ id: m.id, type: 'progress', stage }));
}

self.onmessage = async ({ data: m }) => {
  if (m.prepare) return sourceAsset(await corePromise, m.source);
  const r = await run(m).catch((e) => ({ ok: false, error: String(e?.message ?? e) }));
  if (!r.ok) return self.postMessage({ id: m.id, type: 'failed', error: r.error });
  const { glb, report, groundMesh } = r;
  self.postMessage({ id: m.id, type: 'done', glb, report, groundMesh }, [glb.buffer, groundMesh.positions.buffer, groundMesh.indices.buffer]);
};
