// The pre-roll view's example shapes. A link carries no mesh, only which sample:
//   'tube'      the generated closed tube, straight into bent by preroll.bend and twisted by preroll.twist;
//   'mannequin' the walk sample's mannequin: its rest (bind) mesh into the first frame of its walk;
//   'file'      a neutral and a target loaded from local files (kept here; a link only names them).
import { skinAssetMesh } from '../../../wasm/js/autorig.mjs';
import { makeTube, shapeOfAsset } from '../../../wasm/js/preroll.mjs';

const loaded = { neutral: null, target: null, version: 0 }; // { name, positions, triangles } each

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

/** Imports a local file's first mesh as the loaded neutral or target → { ok, name } or { ok: false, error }. */
export function loadShape(core, which, bytes, name) {
  const r = core.loadAsset(bytes, name);
  if (!r.ok) return r;
  const s = shapeOfAsset(r.asset, name);
  r.asset.dispose();
  if (!s.ok) return s;
  loaded[which] = { name, positions: s.positions, triangles: s.triangles };
  loaded.version++;
  return { ok: true, name };
}

/** Intermediate shapes from local files: name → positions #V*3; version counts the loads. */
export const fileIntermediates = { shapes: new Map(), version: 0 };

/**
 * Imports a local file's first mesh as an intermediate shape of `of` ({ neutral, triangles }): it must
 * have the neutral's vertex count and triangles → { ok, name } or { ok: false, error } (nothing kept).
 */
export function loadIntermediate(core, bytes, name, of) {
  const r = core.loadAsset(bytes, name);
  if (!r.ok) return r;
  const s = shapeOfAsset(r.asset, name);
  r.asset.dispose();
  if (!s.ok) return s;
  const [v, f, nv, nf] = [s.positions.length / 3, s.triangles.length / 3, of.neutral.length / 3, of.triangles.length / 3];
  if (v !== nv || f !== nf || s.triangles.some((x, i) => x !== of.triangles[i]))
    return { ok: false, error: `${v} vertices and ${f} triangles${v === nv && f === nf ? ' in another order' : ''}, the neutral has ${nv} and ${nf}: an intermediate shape must share the neutral's topology` };
  fileIntermediates.shapes.set(name, s.positions);
  fileIntermediates.version++;
  return { ok: true, name };
}

/**
 * params: the state's parameters; files: state.preroll.files (the names a link recorded)
 * → { ok, neutral #V*3, triangles #F*3, target #V*3, targetTriangles? } or { ok: false, error }.
 */
export function sampleShapes(core, params, files) {
  if (params['preroll.shape'] === 'file') {
    const { neutral, target } = loaded;
    if (neutral && target) return { ok: true, neutral: neutral.positions, triangles: neutral.triangles, target: target.positions, targetTriangles: target.triangles };
    const named = [files.neutral, files.target].filter(Boolean);
    return { ok: false, error: named.length
      ? `the shapes were local files (${named.join(', ')}): a link cannot carry files, load them again (Pre-roll edits)`
      : `load a neutral and a target first (Pre-roll edits: Load neutral…, Load target…)` };
  }
  if (params['preroll.shape'] === 'mannequin') return mannequinShapes(core);
  const tube = makeTube(core, { bend: params['preroll.bend'], twist: params['preroll.twist'] });
  return tube.ok ? { ok: true, neutral: tube.positions, triangles: tube.triangles, target: tube.target } : tube;
}
