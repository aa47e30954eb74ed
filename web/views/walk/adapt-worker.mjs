// The walk view's adapt in a Web Worker (adapt-client.mjs posts to it): its own core, the clip and
// the loaded ground file kept between jobs (loaded again only when their key changes), then per
// job adapt-job.mjs's adaptWalk, the page's own code path.
//
// → { id, source: { key, sample } | { key, bytes?, name }, mesh: { key, bytes?, name } | null, clip, terrain, params }
//   (bytes left out: the file of that key is already here, adapt-client.mjs sends each once)
// ← { id, type: 'progress', stage } ('loading' when a file is read, then adaptWalk's) … then { id, type: 'done', local, report, groundMesh } | { id, type: 'failed', error }
//   (local: the adapted clip's transforms, which the page puts on its own asset of the same content)
import { loadCore } from '../../../wasm/js/core.mjs';
import { adaptWalk, groundFromFile } from './adapt-job.mjs';

const corePromise = loadCore();
const kept = { source: { key: null, asset: null }, mesh: { key: null, ground: null } };

/** The clip's asset for `source`, loaded once per key → { ok, asset } or { ok: false, error }. */
function sourceAsset(core, source) {
  if (kept.source.key === source.key) return { ok: true, asset: kept.source.asset };
  if (!source.sample && !source.bytes) return { ok: false, error: `${source.name}: not sent to the worker` };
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
  if (!mesh.bytes) return { ok: false, error: `${mesh.name}: not sent to the worker` };
  kept.mesh.ground?.dispose();
  kept.mesh = { key: null, ground: null };
  const r = groundFromFile(core, mesh);
  if (r.ok) kept.mesh = { key: mesh.key, ground: r.ground };
  return r;
}

async function run(m) {
  const core = await corePromise;
  const stage = (name) => self.postMessage({ id: m.id, type: 'progress', stage: name });
  if (kept.source.key !== m.source.key || (m.mesh && kept.mesh.key !== m.mesh.key)) stage('loading');
  const src = sourceAsset(core, m.source);
  if (!src.ok) return { ok: false, error: `The clip could not be loaded: ${src.error}` };
  const g = meshGround(core, m.mesh);
  if (!g.ok) return g;
  return adaptWalk(core, src.asset, m, g.ground, stage);
}

self.onmessage = async ({ data: m }) => {
  const r = await run(m).catch((e) => ({ ok: false, error: String(e?.message ?? e) }));
  if (!r.ok) return self.postMessage({ id: m.id, type: 'failed', error: r.error });
  const { local, report, groundMesh } = r;
  self.postMessage({ id: m.id, type: 'done', local, report, groundMesh }, [local.buffer, groundMesh.positions.buffer, groundMesh.indices.buffer]);
};
