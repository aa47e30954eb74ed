// The pre-roll view's example shapes. A link carries no mesh, only which sample:
//   'tube'      the generated closed tube, straight into bent by preroll.bend and twisted by preroll.twist;
//   'mannequin' the walk sample's mannequin: its rest (bind) mesh into the first frame of its walk;
//   'file'      a neutral and a target loaded from local files (kept here; a link only names them) or
//               fetched from URLs (state.preroll.urls: a link reopens them).
import { skinAssetMesh } from '../../../wasm/js/autorig.mjs';
import { makeTube, shapeOfAsset } from '../../../wasm/js/preroll.mjs';
import { baseName, fetchBytes } from '../../app/content.mjs';
import { SHAPES } from './preroll-state.mjs';

const loaded = { neutral: null, target: null, version: 0 }; // { name, url ('' for a local file), positions, triangles } each
const failedUrls = new Map(); // url → why it could not be fetched or read

let mannequin = null; // built once: { ok, neutral, triangles, target } or the failure

function mannequinShapes(core) {
  if (mannequin) return mannequin;
  const s = core.sample('walk');
  if (!s.ok) return (mannequin = { ok: false, error: `the mannequin sample failed: ${s.error}` });
  const mesh = s.asset.mesh(0);
  const posed = skinAssetMesh(core, s.asset, 0, 0, 0);
  s.asset.dispose();
  if (!mesh || !posed.ok) return (mannequin = { ok: false, error: `the mannequin sample has no skinned mesh: ${posed.error ?? ''}` });
  return (mannequin = { ok: true, neutral: mesh.positions, triangles: mesh.indices, target: posed.positions });
}

/** The key of the shapes a parameter set picks (equal keys, equal shapes). */
export function shapeKey(p) {
  const shape = p['preroll.shape'];
  return JSON.stringify(shape === 'tube' ? [shape, p['preroll.bend'], p['preroll.twist']] : shape === 'file' ? [shape, loaded.version] : [shape]);
}

/** "V vertices and F triangles" of a mesh that is not of the topology of `of` ({ neutral, triangles }), or '' when it is. */
export function topologyDifference(positions, triangles, of) {
  const [v, f, nv, nf] = [positions.length / 3, triangles.length / 3, of.neutral.length / 3, of.triangles.length / 3];
  if (v === nv && f === nf && triangles.every((x, i) => x === of.triangles[i])) return '';
  return `${v} vertices and ${f} triangles${v === nv && f === nf ? ' in another order' : ''}`;
}

/** Why shape s ({ positions, triangles }) is not of the topology of `of` as a `what`, or ''. */
function topologyProblem(s, of, what) {
  const d = topologyDifference(s.positions, s.triangles, of);
  return d && `${d}, the neutral has ${of.neutral.length / 3} and ${of.triangles.length / 3}: ${what} must share the neutral's topology`;
}

/**
 * Imports a file's first mesh (url: where it was fetched, '' for a local file) as the loaded neutral
 * or target → { ok, name, dropped } or { ok: false, error } (nothing kept). A target must have the
 * loaded neutral's topology; a neutral of another topology than the loaded target drops the target
 * (dropped: true: load its target next).
 */
export function loadShape(core, which, bytes, name, url = '') {
  const r = core.loadAsset(bytes, name);
  if (!r.ok) return r;
  const s = shapeOfAsset(r.asset, name);
  r.asset.dispose();
  if (!s.ok) return s;
  const shape = { name, url, positions: s.positions, triangles: s.triangles };
  const asNeutral = (n) => ({ neutral: n.positions, triangles: n.triangles });
  const problem = which === 'target' && loaded.neutral ? topologyProblem(shape, asNeutral(loaded.neutral), 'a target') : '';
  if (problem) return { ok: false, error: problem };
  const dropped = which === 'neutral' && !!loaded.target && !!topologyProblem(loaded.target, asNeutral(shape), 'the target');
  loaded[which] = shape;
  if (dropped) loaded.target = null;
  loaded.version++;
  return { ok: true, name, dropped };
}

/** Which neutral and target are loaded: { neutral, target }, each { name, url ('' local) } or null. */
export const loadedEnds = () => Object.fromEntries(SHAPES.map((w) => [w, loaded[w] && { name: loaded[w].name, url: loaded[w].url }]));

/** Intermediate shapes from files: name (a URL's: the URL) → positions #V*3; version counts the loads. */
export const fileIntermediates = { shapes: new Map(), version: 0 };

/**
 * Imports a file's first mesh (name: its file name, which says the format) as an intermediate shape
 * of `of` ({ neutral, triangles }), kept as `key`: it must have the neutral's vertex count and
 * triangles → { ok, name } or { ok: false, error } (nothing kept).
 */
export function loadIntermediate(core, bytes, name, of, key = name) {
  const r = core.loadAsset(bytes, name);
  if (!r.ok) return r;
  const s = shapeOfAsset(r.asset, name);
  r.asset.dispose();
  if (!s.ok) return s;
  const problem = topologyProblem(s, of, 'an intermediate shape');
  if (problem) return { ok: false, error: problem };
  fileIntermediates.shapes.set(key, s.positions);
  fileIntermediates.version++;
  return { ok: true, name };
}

/** A shape's name from its URL: the file name of its path. */
export const urlName = (url) => baseName(new URL(url, location.href).pathname);

/** Fetches url → { ok, bytes, name } or { ok: false, error } (the error is remembered for sampleShapes). */
export async function fetchShape(url) {
  const r = await fetchBytes(url);
  if (r.ok) failedUrls.delete(url);
  else failedUrls.set(url, r.error);
  return r.ok ? { ok: true, bytes: r.bytes, name: urlName(url) } : r;
}

/** What a state holds by URL and this page has not loaded yet: [{ which: 'neutral' | 'target' | 'via', url }]. */
function missingUrls(s) {
  const ends = s.params['preroll.shape'] === 'file' ? SHAPES.filter((w) => s.preroll.urls[w] && loaded[w]?.url !== s.preroll.urls[w]).map((w) => ({ which: w, url: s.preroll.urls[w] })) : [];
  const via = s.preroll.via.filter((v) => v.source === 'url' && !fileIntermediates.shapes.has(v.url)).map((v) => ({ which: 'via', url: v.url }));
  return [...ends, ...via];
}

/**
 * Fetches and imports the shapes state s gives by URL (a link's) that are not loaded yet; each
 * failure is remembered, for sampleShapes / the view to report. Intermediate shapes are checked
 * against the state's neutral.
 */
export async function fetchLinkedShapes(core, s) {
  const list = missingUrls(s);
  const fetched = await Promise.all(list.map(({ url }) => fetchShape(url)));
  let of = null;
  for (const [i, { which, url }] of list.entries()) {
    const f = fetched[i];
    if (!f.ok) continue;
    if (which === 'via') of ??= sampleShapes(core, s.params, s.preroll); // after the ends (missingUrls' order)
    const r = which !== 'via' ? loadShape(core, which, f.bytes, f.name, url) : of.ok ? loadIntermediate(core, f.bytes, f.name, of, url) : of;
    if (!r.ok) failedUrls.set(url, `${url}: ${r.error}`);
  }
}

/** An intermediate shape of source 'file' or 'url' → { ok, positions } or { ok: false, error } saying how to get it. */
export function externalIntermediate(v) {
  const key = v.source === 'url' ? v.url : v.name;
  const positions = fileIntermediates.shapes.get(key);
  if (positions) return { ok: true, positions };
  if (v.source === 'file') return { ok: false, error: `a link cannot carry files, load ${v.name} again (Add intermediate from file…) or remove it` };
  return { ok: false, error: failedUrls.get(v.url) ?? `${v.url} is not loaded yet` };
}

/**
 * params: the state's parameters; preroll: state.preroll (the URLs and the local file names a link recorded)
 * → { ok, neutral #V*3, triangles #F*3, target #V*3, targetTriangles? } or { ok: false, error } naming the missing shape.
 */
export function sampleShapes(core, params, preroll) {
  if (params['preroll.shape'] === 'file') {
    const { urls, files } = preroll;
    // A shape of the state by URL must be the one fetched from there; a local one, any loaded file.
    const missing = SHAPES.filter((w) => !loaded[w] || (urls[w] && loaded[w].url !== urls[w]));
    const { neutral, target } = loaded;
    if (!missing.length) return { ok: true, neutral: neutral.positions, triangles: neutral.triangles, target: target.positions, targetTriangles: target.triangles };
    const why = missing.map((w) => urls[w] ? `the ${w} ${failedUrls.get(urls[w]) ?? `${urls[w]} is not loaded yet`}`
      : files[w] ? `the ${w} was a local file (${files[w]}): a link cannot carry files, load it again (Pre-roll edits: Load ${w}…)`
      : `load a ${w} first (Pre-roll edits: Load ${w}… or ${w} URL)`);
    return { ok: false, error: why.join('; ') };
  }
  if (params['preroll.shape'] === 'mannequin') return mannequinShapes(core);
  const tube = makeTube(core, { bend: params['preroll.bend'], twist: params['preroll.twist'] });
  return tube.ok ? { ok: true, neutral: tube.positions, triangles: tube.triangles, target: tube.target } : tube;
}
