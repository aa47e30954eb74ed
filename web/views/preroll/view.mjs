// The page's pre-roll view (issue 5): the built-in tube sample (neutral straight, target bent and
// twisted by preroll.bend / preroll.twist) interpolated over preroll.frames frames by
// wasm/js/preroll.mjs, one frame shown at a time on the shared timeline, coloured by face-area
// deviation. A failed rebuild (e.g. hold >= N) keeps the previous result and reports the error.
import * as THREE from 'three';
import { createPreroll, makeTube } from '../../../wasm/js/preroll.mjs';
import { createLegend } from './legend.mjs';
import { PrerollMesh } from './mesh.mjs';

export const PREROLL_FPS = 24; // the timeline's rate for pre-roll frames
const FOV = 40; // as the walk view's camera
const VIEW_DIRECTION = new THREE.Vector3(1, 0.35, 0.9).normalize();

/** The inputs that need a new createPreroll (the method only changes which frames are read). */
const buildKey = (p) => JSON.stringify(['frames', 'ease', 'hold', 'align', 'bend', 'twist'].map((k) => p[`preroll.${k}`]));

/**
 * core: the loaded Core; scene: a WalkScene (its THREE scene and camera are shared with the walk view);
 * overlay: the element the legend goes in.
 * Returns { sync(state) → { ok, error }, show(state), clip(), cameraFraming(), setVisible(bool), numbers }.
 */
export function createPrerollView(core, scene, overlay) {
  const legend = createLegend(overlay);
  let built = null; // { key, preroll, frames, mesh, box, sequences: { method: sequence result } }
  let failedKey = '';
  let shownFrame = '';
  let numbers = null;

  function build(params) {
    const tube = makeTube(core, { bend: params['preroll.bend'], twist: params['preroll.twist'] });
    if (!tube.ok) return tube;
    const frames = params['preroll.frames'];
    const r = createPreroll(core, {
      neutral: tube.positions, triangles: tube.triangles, target: tube.target,
      frames, hold: params['preroll.hold'], ease: params['preroll.ease'], align: params['preroll.align'],
    });
    if (!r.ok) return r;
    const poisson = r.preroll.sequence('poisson');
    if (!poisson.ok) {
      r.preroll.dispose();
      return poisson;
    }
    // The camera frames every frame (the aligned neutral is turned towards the target).
    const box = new THREE.Box3().setFromArray(poisson.positions);
    return { ok: true, preroll: r.preroll, frames, triangles: tube.triangles, box, poisson };
  }

  function sequenceOf(method) {
    if (!built.sequences[method]) {
      const s = built.preroll.sequence(method);
      built.sequences[method] = s.ok ? s : { areaP95: NaN, volumeDeviationMax: NaN };
    }
    return built.sequences[method];
  }

  return {
    /** Rebuilds when the state's pre-roll inputs changed. On failure the previous result stays. */
    sync(state) {
      const key = buildKey(state.params);
      if (built?.key === key || failedKey === key) return { ok: true };
      const r = build(state.params);
      if (!r.ok) {
        failedKey = key;
        return { ok: false, error: `Pre-roll: ${r.error}` };
      }
      failedKey = '';
      if (built) {
        built.mesh.dispose();
        built.preroll.dispose();
      }
      built = { key, preroll: r.preroll, frames: r.frames, mesh: new PrerollMesh(r.triangles), box: r.box, sequences: { poisson: r.poisson } };
      built.mesh.object.visible = state.mode === 'preroll';
      scene.scene.add(built.mesh.object);
      shownFrame = '';
      return { ok: true };
    },
    get shown() {
      return !!built;
    },
    /** Shows the state's frame (rounded, clamped to 0..N) with the state's method. */
    show(state) {
      if (!built) return;
      const method = state.params['preroll.method'];
      const f = Math.min(built.frames, Math.max(0, Math.round(state.frame)));
      const key = `${built.key}|${method}|${f}`;
      if (key === shownFrame) return;
      const r = built.preroll.frame(f, method);
      if (!r.ok) return;
      built.mesh.show(r.positions, r.faceDeviation);
      shownFrame = key;
      const s = sequenceOf(method);
      numbers = { method, frame: f, frameP95: r.measures.areaP95, p95: s.areaP95, volumeDeviationMax: s.volumeDeviationMax };
      legend.update({ ...numbers, sequenceP95: s.areaP95 });
      scene.needsRender = true;
    },
    /** The shown pre-roll as a clip for the timeline: frames 0..N. */
    clip() {
      return built ? { name: 'pre-roll', fps: PREROLL_FPS, frames: built.frames + 1 } : null;
    },
    /** A camera { position, target } that frames the neutral and the target, or null. */
    cameraFraming() {
      if (!built) return null;
      const center = built.box.getCenter(new THREE.Vector3());
      const radius = Math.max(built.box.getSize(new THREE.Vector3()).length() / 2, 1e-3);
      const distance = (radius / Math.sin(THREE.MathUtils.degToRad(FOV / 2))) * 1.05;
      return { target: center.toArray(), position: center.clone().addScaledVector(VIEW_DIRECTION, distance).toArray() };
    },
    setVisible(v) {
      if (built) built.mesh.object.visible = v;
      legend.setVisible(v && !!built);
      scene.needsRender = true;
    },
    /** { method, frame, frameP95, p95 (pooled over the in-between frames), volumeDeviationMax } or null. */
    get numbers() {
      return numbers;
    },
  };
}
