// The pre-roll view's built-in example shapes (a link carries no mesh, only which sample):
//   'tube'      the generated closed tube, straight into bent by preroll.bend and twisted by preroll.twist;
//   'mannequin' the walk sample's mannequin: its rest (bind) mesh into the first frame of its walk.
import { skinAssetMesh } from '../../../wasm/js/autorig.mjs';
import { makeTube } from '../../../wasm/js/preroll.mjs';

export const SHAPES = ['tube', 'mannequin'];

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
export const shapeKey = (p) => JSON.stringify(p['preroll.shape'] === 'tube' ? ['tube', p['preroll.bend'], p['preroll.twist']] : [p['preroll.shape']]);

/** params: the state's parameters → { ok, neutral #V*3, triangles #F*3, target #V*3 } or { ok: false, error }. */
export function sampleShapes(core, params) {
  if (params['preroll.shape'] === 'mannequin') return mannequinShapes(core);
  const tube = makeTube(core, { bend: params['preroll.bend'], twist: params['preroll.twist'] });
  return tube.ok ? { ok: true, neutral: tube.positions, triangles: tube.triangles, target: tube.target } : tube;
}
