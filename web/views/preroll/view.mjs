// The page's pre-roll view: a built-in pair of shapes (shapes.mjs) interpolated over
// preroll.frames frames by one of three routes — Poisson shape interpolation or linear blending
// (wasm/js/preroll.mjs, with the state's alignment and intermediate shapes) or the rig route
// (rig-route.mjs, with the state's pose fixes, its skeleton drawn over the mesh) — one frame shown at
// a time on the shared timeline, coloured by face-area deviation, every route's figures side by side
// in the legend, the key frames as markers on the timeline. With a shot (shot.mjs: the mannequin's
// walk, or files) the timeline runs on through the shot's own frames, the pre-roll counting −N … −1 into
// its frame 0, played at its rate, and the last frames take on its first step (the velocity match).
// A rebuild that fails keeps the previous result and reports the error; a rig route that fails (not a
// human shape) leaves the Poisson route.
import * as THREE from 'three';
import { createPreroll, lastStepMismatch } from '../../../wasm/js/preroll.mjs';
import { createPrerollControls, viaLabel } from './controls.mjs';
import { createAlignGizmo } from './gizmo.mjs';
import { createKeyStrip } from './keys.mjs';
import { createLegend } from './legend.mjs';
import { PrerollMesh } from './mesh.mjs';
import { alignMatrix } from './preroll-state.mjs';
import { RigRoute, rigKey } from './rig-route.mjs';
import { externalIntermediate, fetchLinkedShapes, fileIntermediates, loadIntermediate, loadShape, sampleShapes, shapeKey } from './shapes.mjs';
import { objSequenceZip } from './export.mjs';
import { fetchLinkedShot, fetchShot, keptFrame, loadShot, shotKey, shotOf, topologyProblem, velocityMatch } from './shot.mjs';
import { createShotControls } from './shot-controls.mjs';
import { SkeletonOverlay } from './skeleton.mjs';
import { frameLabel } from '../../app/timeline.mjs';

export const PREROLL_FPS = 24; // the timeline's rate for pre-roll frames
const FOV = 40; // as the walk view's camera
const VIEW_DIRECTION = new THREE.Vector3(1, 0.35, 0.9).normalize();

const usesRig = (s) => s.params['preroll.method'] === 'rig' || s.params['preroll.compare'] === 'rig' || s.preroll.via.some((v) => v.source === 'rig');
const alignOf = (s) => (s.params['preroll.align'] === 'manual' ? s.preroll.align : s.params['preroll.align']);
/** The inputs of the Poisson route without its intermediate shapes. */
const plainKey = (s) => JSON.stringify([shapeKey(s.params), ...['frames', 'ease', 'hold', 'settle', 'intermediates'].map((k) => s.params[`preroll.${k}`]), alignOf(s)]);
/** … and with them (a rig-route shape depends on the rig and its fixes). */
const poissonKey = (s) => JSON.stringify([plainKey(s), s.preroll.via, s.preroll.via.some((v) => v.source === 'rig') ? [rigKey(s.params), s.preroll.fixes] : null,
  s.preroll.via.some((v) => v.source === 'file' || v.source === 'url') ? fileIntermediates.version : null]);

function prerollOptions(s, shapes, via = [], velocity = null) {
  const p = s.params;
  const manual = p['preroll.align'] === 'manual';
  return {
    neutral: shapes.neutral, triangles: shapes.triangles, target: shapes.target, targetTriangles: shapes.targetTriangles, via,
    frames: p['preroll.frames'], hold: p['preroll.hold'], ease: p['preroll.ease'],
    settle: velocity?.on ? 0 : p['preroll.settle'], // a matched shot is met moving, not at rest
    intermediates: p['preroll.intermediates'],
    align: manual ? 'matrix' : p['preroll.align'], ...(manual ? { matrix: alignMatrix(s.preroll.align) } : {}),
    // The pre-roll plays at the shot's rate, so one pre-roll step is one shot step.
    ...(velocity?.on ? { shotNext: velocity.next, shotNextTriangles: shapes.triangles, shotStep: 1, matchFrames: velocity.frames } : {}),
  };
}

/**
 * core: the loaded Core; scene: the Viewer (app/viewer.mjs; its THREE scene and camera are shared with the walk view);
 * overlay: the element the legend and the key strip go in.
 * Returns { sync(state) → { ok, error }, show(state), clip(), cameraFraming(), setVisible(bool),
 *   attach(gui, store, notice), numbers, proposal(state), loadShape(which, bytes, name, url), fetchShapes(state),
 *   loadShot(files), fetchShot(url, frames),
 *   exportGlb(state), exportObj(state), exportObjSequence() }.
 */
export function createPrerollView(core, scene, overlay) {
  const legend = createLegend(overlay);
  let strip = null;
  let controls = null;
  let gizmo = null; // TransformControls on the neutral for manual alignment (gizmo.mjs)
  let store = null;
  let shapes = null; // { key, neutral, triangles, target }: the shown shapes (a file shot's first frame is their target)
  let baseShapes = null; // the same from the state's shape choice alone (sampleShapes)
  let shot = null; // { key, shot: null | { name, fps, frames, triangles } } (shot.mjs) of the last sync
  let shotControls = null;
  let pageNotice = null;
  let poisson = null; // { key, preroll, frames, box, sequences: { method: sequence result } }
  let plain = null; // { key, preroll } or { key, error }: the Poisson route without intermediates (proposals)
  let rig = null; // { key, route } or { key, error }
  let mesh = null; // PrerollMesh of shapes.triangles
  let beside = null; // PrerollMesh of the compared route, beside the shown one (preroll.compare)
  let skeleton = null; // SkeletonOverlay of rig.route
  let failedKey = '';
  let failedShapes = '';
  let shownKey = '';
  let shown = null; // { route, frame, positions } of the frame on screen
  let numbers = null;
  let visible = false;
  let pickedJoint = -1;

  function dropRig() {
    skeleton?.dispose();
    skeleton = null;
    rig?.route?.dispose();
    rig = null;
  }
  function ensureRig(s, forShapes) {
    const key = rigKey(s.params);
    if (rig?.key === key) return { ok: true, built: false };
    dropRig();
    const r = RigRoute.build(core, forShapes, s.params);
    if (!r.ok) {
      rig = { key, error: r.error };
      return { ok: false, error: `Rig route: ${r.error}. The Poisson route stays available (route: poisson).` };
    }
    rig = { key, route: r.route };
    skeleton = new SkeletonOverlay(r.route.rig.skeleton.parents);
    skeleton.object.visible = false;
    scene.scene.add(skeleton.object);
    return { ok: true, built: true };
  }
  function ensurePlain(s, forShapes) {
    const key = JSON.stringify([plainKey(s), forShapes.key]);
    if (plain?.key === key) return plain;
    plain?.preroll?.dispose();
    const r = createPreroll(core, prerollOptions(s, forShapes));
    plain = r.ok ? { key, preroll: r.preroll } : { key, error: r.error };
    return plain;
  }
  /** The intermediate shapes of the state as createPreroll's via, or an error. */
  function viaShapes(s, forShapes) {
    const via = [];
    for (const [i, v] of s.preroll.via.entries()) {
      const name = `intermediate ${i + 1} (${viaLabel(v)})`;
      let positions;
      if (v.source === 'file' || v.source === 'url') {
        const r = externalIntermediate(v);
        if (!r.ok) return { ok: false, error: `${name}: ${r.error}` };
        positions = r.positions;
      } else if (v.source === 'rig') {
        if (!rig?.route) return { ok: false, error: `${name}: the rig route is not available${rig?.error ? ` (${rig.error})` : ''}` };
        positions = rig.route.meshes[v.at];
        if (!positions) return { ok: false, error: `${name}: the rig route has frames 0..${rig.route.frames}` };
      } else {
        const p = ensurePlain(s, forShapes);
        const proposal = p.preroll ? p.preroll.propose(0) : p;
        if (!proposal.ok) return { ok: false, error: `${name}: ${proposal.error}` };
        positions = proposal.positions;
      }
      via.push({ name, positions, frame: v.frame });
    }
    return { ok: true, via };
  }

  function buildPoisson(s, forShapes, forShot) {
    const via = viaShapes(s, forShapes);
    if (!via.ok) return via;
    const velocity = velocityMatch(s.params, s.preroll.via, forShot);
    const r = createPreroll(core, prerollOptions(s, forShapes, via.via, velocity));
    if (!r.ok) return r;
    const seq = r.preroll.sequence('poisson');
    if (!seq.ok) {
      r.preroll.dispose();
      return seq;
    }
    // The camera frames every frame (the aligned neutral is turned towards the target).
    const box = new THREE.Box3().setFromArray(seq.positions);
    for (const p of forShot?.frames ?? []) box.union(new THREE.Box3().setFromArray(p));
    return { ok: true, preroll: r.preroll, frames: s.params['preroll.frames'], box, sequences: { poisson: seq }, shot: forShot, velocity, mismatch: {},
      still: forShot ? new Float32Array(forShapes.triangles.length / 3) : null };
  }

  function sequenceOf(method) {
    if (!poisson.sequences[method]) {
      const s = poisson.preroll.sequence(method);
      poisson.sequences[method] = s.ok ? s : { areaP95: NaN, volumeDeviationMax: NaN };
    }
    return poisson.sequences[method];
  }

  function markers(s) {
    if (!poisson) return [];
    const sel = controls?.selection ?? {};
    const out = [];
    const via = s.preroll.via;
    poisson.preroll.info.givenKeyFrames.forEach((frame, i, all) => {
      if (i > 0 && i < all.length - 1) return;
      const what = i === 0 ? 'the aligned neutral' : poisson.shot ? `the shot's first frame (${poisson.shot.name})` : 'the target';
      out.push({ kind: 'key', frame, index: i, label: `frame ${labelOf(frame)}: ${what}`, selected: false });
    });
    poisson.preroll.info.proposals.forEach((p, i) => out.push({ kind: 'key', frame: p.frame, index: -1 - i,
      label: `frame ${labelOf(p.frame)}: the proposed intermediate shape (intermediates: auto), area deviation p95 ${p.areaP95Before.toFixed(3)} as interpolated, ${p.areaP95After.toFixed(3)} fitted`, selected: false }));
    via.forEach((v, i) => out.push({ kind: 'via', frame: v.frame, index: i, label: `intermediate shape ${i + 1} at frame ${labelOf(v.frame)} (${viaLabel(v)})`, selected: sel.via === i }));
    if (rig?.route && s.params['preroll.method'] === 'rig')
      rig.route.keys.forEach((k, i) => out.push({ kind: 'pose', frame: k.frame, index: i, label: `key pose ${i} at frame ${+k.frame.toFixed(2)} (Pose Fix)`, selected: sel.key === i }));
    return out;
  }

  /** The timeline's number of frame index f: with a shot the pre-roll counts −N … −1 into the shot's frame 0. */
  const labelOf = (f) => frameLabel(view.clip(), f);
  /** The last timeline index: the pre-roll's N, then the shot's frames after its first. */
  const lastIndex = () => poisson.frames + (poisson.shot ? poisson.shot.frames.length - 1 : 0);

  /**
   * The last-step mismatch of a route against the shot's first step (the CLI's figure), or null
   * without a shot. Rig: its last two frames (it never takes the shot's velocity).
   */
  function mismatchOf(route) {
    const sh = poisson.shot;
    if (!sh) return null;
    const k = route === 'rig' ? `rig ${rig.route.fixKey}` : route;
    if (!(k in poisson.mismatch)) {
      const n = poisson.frames;
      const positions = route === 'rig' ? new Float32Array([...rig.route.meshes[n - 1], ...rig.route.meshes[n]]) : sequenceOf(route).positions;
      poisson.mismatch[k] = positions ? lastStepMismatch(positions, sh.frames[0], sh.frames[1], 1) : null;
    }
    return poisson.mismatch[k];
  }

  function nearPiWarning() {
    const n = poisson.preroll.info.nearPi;
    if (!n.length) return '';
    const added = poisson.preroll.info.proposals;
    return n.map((r) => `⚠ frames ${r.fromFrame}..${r.toFrame}: ${r.nearPiFaces} faces rotate near π (up to ${r.maxAngleDegrees.toFixed(0)}°)${r.longWayFaces ? `, ${r.longWayFaces} carried past π` : ''}`).join('; ') +
      (added.length ? ` — passing through the proposed intermediate shape at frame ${added.map((p) => labelOf(p.frame)).join(', ')} (intermediates: auto).`
        : ' — pre-align or add an intermediate shape (Propose).');
  }

  /** Frame f of a route → { ok, positions, deviation, frameP95 } (rig: the rig route must be built). */
  function routeFrame(route, f) {
    if (route === 'rig') return { ok: true, positions: rig.route.meshes[f], deviation: rig.route.figures.faceDeviation[f], frameP95: rig.route.figures.frameP95[f] };
    const r = poisson.preroll.frame(f, route);
    return r.ok ? { ok: true, positions: r.positions, deviation: r.faceDeviation, frameP95: r.measures.areaP95 } : r;
  }
  /** The compared route stands one and a quarter sequence widths to the right (+X). */
  const besideOffset = () => 1.25 * Math.max(poisson.box.max.x - poisson.box.min.x, 0.5 * poisson.box.getSize(new THREE.Vector3()).length());

  /** The in-between frames of a route whose triangles cross (the core's check; cloth and hair break there). */
  function crossingWarning(route) {
    const frames = (sequenceOf(route).selfIntersections ?? []).map((x) => x.frame);
    if (!frames.length) return '';
    const runs = [];
    for (const f of frames) {
      if (runs.length && runs.at(-1)[1] === f - 1) runs.at(-1)[1] = f;
      else runs.push([f, f]);
    }
    return `⚠ ${route}: the mesh crosses itself in frames ${runs.map(([a, b]) => (a === b ? a : `${a}–${b}`)).join(', ')}.`;
  }

  function onPointer(downEvent) {
    const canvas = scene.renderer.domElement;
    const up = (e) => {
      canvas.removeEventListener('pointerup', up);
      if (Math.hypot(e.clientX - downEvent.clientX, e.clientY - downEvent.clientY) > 4 || !skeleton?.object.visible) return;
      const rect = canvas.getBoundingClientRect();
      const j = skeleton.pick(scene.camera, rect.width, rect.height, e.clientX - rect.left, e.clientY - rect.top);
      if (j >= 0) controls?.select({ joint: rig.route.names[j] });
    };
    canvas.addEventListener('pointerup', up);
  }
  scene.renderer.domElement.addEventListener('pointerdown', onPointer);

  const view = {
    /** Rebuilds what the state's pre-roll inputs changed. On failure the previous result stays. */
    sync(s) {
      const errors = [];
      const sk = shapeKey(s.params);
      if (baseShapes?.key !== sk) {
        if (failedShapes === sk) return { ok: true }; // said once; the previous result stays
        const r = sampleShapes(core, s.params, s.preroll);
        if (!r.ok) {
          failedShapes = sk;
          return { ok: false, error: `Pre-roll: ${r.error}` };
        }
        failedShapes = '';
        baseShapes = { key: sk, neutral: r.neutral, triangles: r.triangles, target: r.target, targetTriangles: r.targetTriangles };
      }
      // The shot, said once per choice and not as a failure of the pre-roll (a link keeps its other parameters).
      const hk = JSON.stringify([shotKey(s.params, s.preroll.shotUrl), sk]);
      if (shot?.key !== hk) {
        const r = shotOf(core, s.params, s.preroll.shotFile, s.preroll.shotUrl);
        const problem = r.ok ? (r.shot ? topologyProblem(r.shot, baseShapes) : '') : r.error;
        if (problem) pageNotice?.error(`Shot: ${problem}. The pre-roll stops at the target.`);
        shot = { key: hk, shot: problem ? null : r.shot };
      }
      const replaced = shot.shot && s.params['preroll.shot'] === 'file'; // a file shot starts the shot: its first frame is the target
      const ek = JSON.stringify([sk, replaced ? hk : null]);
      let nextShapes = shapes;
      if (shapes?.key !== ek) {
        nextShapes = replaced ? { ...baseShapes, key: ek, target: shot.shot.frames[0], targetTriangles: shot.shot.triangles } : { ...baseShapes, key: ek };
        if (shapes) dropRig(); // the rig belongs to the previous shapes
      }
      if (usesRig(s)) {
        const r = ensureRig(s, nextShapes);
        if (!r.ok) errors.push(r.error);
        if (rig?.route) {
          const before = rig.route.fixKey;
          const a = rig.route.apply(s.preroll.fixes);
          if (!a.ok) errors.push(`Rig route: ${a.error}`);
          else if (rig.route.fixKey !== before) errors.push(...a.problems.map((p) => `Pose Fix: ${p}.`));
        }
      }
      const velocity = velocityMatch(s.params, s.preroll.via, shot.shot);
      const key = JSON.stringify([poissonKey(s), ek, velocity && [hk, velocity.on, velocity.frames]]);
      let frame; // the frame to show when N changed before a shot (keptFrame), else undefined
      if (poisson?.key !== key && failedKey !== key) {
        const r = buildPoisson(s, nextShapes, shot.shot);
        if (!r.ok) {
          failedKey = key;
          errors.push(`Pre-roll: ${r.error}`);
          if (nextShapes !== shapes) dropRig(); // keep the shown shapes consistent
        } else {
          failedKey = '';
          if (poisson?.shot && r.shot && poisson.frames !== r.frames) frame = keptFrame(s.frame, poisson.frames, r.frames);
          poisson?.preroll.dispose();
          poisson = { key, ...r };
          if (nextShapes !== shapes || !mesh) {
            mesh?.dispose();
            beside?.dispose();
            mesh = new PrerollMesh(nextShapes.triangles);
            beside = new PrerollMesh(nextShapes.triangles);
            beside.object.name = 'pre-roll compared mesh';
            scene.scene.add(mesh.object, beside.object);
          }
          shapes = nextShapes;
          shownKey = '';
        }
      }
      view.setVisible(s.mode === 'preroll');
      shownKey = '';
      return errors.length ? { ok: false, error: errors.join(' '), frame } : { ok: true, frame };
    },
    get shown() {
      return !!poisson;
    },
    /** Shows the state's frame (rounded, clamped to 0..N) on the state's route (Poisson when the rig route failed). */
    show(s) {
      if (!poisson) return;
      const method = s.params['preroll.method'];
      const rigShown = method === 'rig' && rig?.route && rig.key === rigKey(s.params) && rig.route.frames === poisson.frames;
      const route = rigShown ? 'rig' : method === 'rig' ? 'poisson' : method;
      const f = Math.min(lastIndex(), Math.max(0, Math.round(s.frame)));
      const inShot = f > poisson.frames; // the shot's own frame, as loaded: nothing interpolated, no deviation
      const shotFrame = inShot && { ok: true, positions: poisson.shot.frames[f - poisson.frames], deviation: poisson.still, frameP95: null };
      const sel = controls?.selection;
      pickedJoint = rigShown && sel ? rig.route.names.indexOf(sel.joint) : -1;
      const rigReady = rig?.route && rig.key === rigKey(s.params) && rig.route.frames === poisson.frames;
      const wanted = s.params['preroll.compare'];
      const compared = wanted !== 'none' && wanted !== route && (wanted !== 'rig' || rigReady) ? wanted : null;
      const key = JSON.stringify([poisson.key, rigReady && rig.route.fixKey, route, compared, f, pickedJoint, sel]);
      if (key !== shownKey) {
        const r = shotFrame || routeFrame(route, f);
        if (!r.ok) return;
        const { positions, deviation, frameP95 } = r;
        if (rigShown && !inShot) skeleton.show(rig.route.joints[f], pickedJoint);
        mesh.show(positions, deviation);
        if (skeleton) skeleton.object.visible = visible && !!rigShown && !inShot;
        const other = compared && (shotFrame || routeFrame(compared, f));
        beside.object.visible = visible && !!other?.ok;
        if (other?.ok) {
          beside.show(other.positions, other.deviation);
          beside.object.position.x = besideOffset();
        }
        shown = { route, frame: f, positions };
        shownKey = key;
        const figures = (m) => ({ p95: sequenceOf(m).areaP95, volumeDeviationMax: sequenceOf(m).volumeDeviationMax });
        const routes = {
          poisson: figures('poisson'),
          linear: figures('linear'),
          rig: rig?.route ? { p95: rig.route.figures.areaP95, volumeDeviationMax: rig.route.figures.volumeDeviationMax } : null,
        };
        const mine = routes[route];
        const centroid = [0, 1, 2].map((k) => positions.reduce((sum, x, i) => (i % 3 === k ? sum + x : sum), 0) / (positions.length / 3));
        numbers = {
          method: route, frame: f, frameP95, p95: mine.p95, volumeDeviationMax: mine.volumeDeviationMax, routes, centroid,
          keyFrames: Array.from(poisson.preroll.info.keyFrames), givenKeyFrames: Array.from(poisson.preroll.info.givenKeyFrames), via: s.preroll.via.length, compared: other?.ok ? compared : null,
          crossingFrames: route === 'rig' ? null : (sequenceOf(route).selfIntersections ?? []).map((x) => x.frame),
          rig: rig ? (rig.route ? { joints: rig.route.names.length, keyFrames: rig.route.keys.map((k) => k.frame), targetError: rig.route.targetError } : { error: rig.error }) : null,
          label: labelOf(f), inShot,
          shot: poisson.shot && { name: poisson.shot.name, frames: poisson.shot.frames.length, fps: view.clip().fps, first: poisson.frames,
            match: poisson.velocity.on, matchFrames: poisson.velocity.frames, why: poisson.velocity.why, lastStepMismatch: mismatchOf(route) },
        };
        shotControls?.readout(numbers);
        legend.update({ ...numbers, frame: numbers.label, sequenceP95: mine.p95, warning: route === 'rig' ? '' : [nearPiWarning(), crossingWarning(route)].filter(Boolean).join(' ') });
        scene.needsRender = true;
      }
      strip?.update(markers(s), lastIndex());
    },
    /**
     * The shown pre-roll as a clip for the timeline: frames 0..N, then the shot's frames after its
     * first (labelled from firstLabel: −N … 0 …, or endFrame − N … endFrame … with preroll.endFrame), at the shot's rate (an OBJ sequence has none: 24 fps).
     */
    clip() {
      if (!poisson) return null;
      const sh = poisson.shot;
      const end = store?.get().params['preroll.endFrame'] ?? 0; // the target's (the shot's first frame's) number
      return { name: 'pre-roll', fps: sh?.fps ?? PREROLL_FPS, frames: lastIndex() + 1, firstLabel: end ? end - poisson.frames : sh ? -poisson.frames : 0 };
    },
    /** A camera { position, target } that frames the neutral and the target, or null. */
    cameraFraming() {
      if (!poisson) return null;
      const box = poisson.box.clone();
      if (store && store.get().params['preroll.compare'] !== 'none') box.union(poisson.box.clone().translate(new THREE.Vector3(besideOffset(), 0, 0)));
      const center = box.getCenter(new THREE.Vector3());
      const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 1e-3);
      const distance = (radius / Math.sin(THREE.MathUtils.degToRad(FOV / 2))) * 1.05;
      return { target: center.toArray(), position: center.clone().addScaledVector(VIEW_DIRECTION, distance).toArray() };
    },
    setVisible(v) {
      visible = v;
      if (mesh) mesh.object.visible = v;
      if (beside && !v) beside.object.visible = false;
      if (skeleton) skeleton.object.visible = v && shown?.route === 'rig' && shown.frame <= poisson.frames;
      legend.setVisible(v && !!poisson);
      strip?.setVisible(v && !!poisson);
      if (store) {
        controls.update(store.get());
        gizmo.update(store.get());
        shotControls.update(store.get());
      }
      scene.needsRender = true;
    },
    /** Adds the editing controls to the panel's gui and the key strip over the timeline's scrub bar. */
    attach(gui, appStore, notice, scrub) {
      store = appStore;
      gizmo = createAlignGizmo(scene, store);
      controls = createPrerollControls(gui, store, view, notice);
      pageNotice = notice;
      shotControls = createShotControls(gui, store, view, notice, legend.element);
      strip = createKeyStrip(overlay, scrub, (m) => {
        if (m.kind === 'via') controls.select({ via: m.index });
        if (m.kind === 'pose') controls.select({ key: m.index });
        store.set({ frame: Math.round(m.frame), playing: false });
        shownKey = '';
      });
      store.subscribe((s, changed) => {
        if (changed.has('preroll') || changed.has('params') || changed.has('mode')) {
          controls.update(s);
          gizmo.update(s);
          shotControls.update(s);
        }
      });
      controls.update(store.get());
      gizmo.update(store.get());
      shotControls.update(store.get());
      strip.setVisible(visible && !!poisson);
    },
    /** Loads local files as the shot (one GLB/glTF, or an OBJ sequence) of the shown shapes' topology → { ok, shot } or { ok: false, error }. */
    loadShot(files) {
      if (!baseShapes) return { ok: false, error: 'no pre-roll is shown' };
      return loadShot(core, files, baseShapes);
    },
    /** Fetches a shot URL (a GLB/glTF, or a pattern of `frames` OBJ files) as the shot → the same answer (a refused one keeps the shot). */
    async fetchShot(url, frames) {
      if (!baseShapes) return { ok: false, error: 'no pre-roll is shown' };
      return fetchShot(core, url, frames, baseShapes);
    },
    /** The shown frame's deviation numbers and every route's figures, or null. */
    get numbers() {
      return numbers;
    },
    /** Joint names of the rig route, or null when it is not built. */
    get rigNames() {
      return rig?.route ? rig.route.names : null;
    },
    get rigKeyCount() {
      return rig?.route ? rig.route.keys.length : 0;
    },
    /**
     * The core's proposed intermediate shape for the state's pre-roll without intermediates → { ok, frame,
     * areaP95Before, areaP95After } (that frame's area deviation as interpolated and as fitted).
     */
    proposal(s) {
      if (!shapes) return { ok: false, error: 'no pre-roll is shown' };
      const p = ensurePlain(s, shapes);
      if (!p.preroll) return { ok: false, error: p.error };
      const r = p.preroll.propose(0);
      return r.ok ? { ok: true, frame: r.frame, areaP95Before: r.areaP95Before, areaP95After: r.areaP95After } : r;
    },
    /** The manual alignment's gizmo ({ update, setMode, controls }), once attached. */
    get gizmo() {
      return gizmo;
    },
    /** Loads a file's first mesh as an intermediate shape (the shown neutral's topology), kept as `key` (a URL's: the URL) → { ok, name } or { ok: false, error }. */
    loadIntermediate(bytes, name, key = name) {
      if (!shapes) return { ok: false, error: 'no pre-roll is shown' };
      return loadIntermediate(core, bytes, name, shapes, key);
    },
    /** Loads a file's first mesh (fetched from url, '' for a local file) as the 'file' shapes' neutral or target → { ok, name } or { ok: false, error }. */
    loadShape(which, bytes, name, url = '') {
      return loadShape(core, which, bytes, name, url);
    },
    /** Fetches the shapes and the shot state s gives by URL (a link's) that are not loaded; sync reports what failed. */
    async fetchShapes(s) {
      await fetchLinkedShapes(core, s);
      const of = sampleShapes(core, s.params, s.preroll); // the shot is checked against them
      if (of.ok) await fetchLinkedShot(core, s, of);
    },
    /** The shown route as GLB bytes: Poisson / linear morph-target animation, or the rig route's skinned clip. */
    exportGlb() {
      if (!shown) return { ok: false, error: 'no pre-roll is shown' };
      const fps = view.clip().fps; // the shot's rate when there is one
      const r = shown.route === 'rig' ? rig.route.exportGlb(fps) : poisson.preroll.exportGlb(shown.route, 'preroll', fps);
      return r.ok ? { ok: true, bytes: r.bytes, name: `preroll-${shown.route}.glb` } : r;
    },
    /** The shown frame as OBJ bytes. */
    exportObj() {
      if (!shown) return { ok: false, error: 'no pre-roll is shown' };
      const r = poisson.preroll.shapeObj(shown.positions, `preroll_${shown.route}_${shown.frame}`);
      return r.ok ? { ok: true, bytes: r.bytes, name: `preroll-${shown.route}.${String(shown.frame).padStart(4, '0')}.obj` } : r;
    },
    /** Every frame of the shown route as OBJ (the CLI's writer) in one zip: preroll-ROUTE.0000.obj … .NNNN.obj. */
    exportObjSequence() {
      if (!shown) return { ok: false, error: 'no pre-roll is shown' };
      const route = shown.route;
      const stem = `preroll-${route}`;
      const r = objSequenceZip(stem, poisson.frames, (f) => (route === 'rig' ? poisson.preroll.shapeObj(rig.route.meshes[f], 'preroll') : poisson.preroll.exportObj(f, route, 'preroll')));
      return r.ok ? { ok: true, bytes: r.bytes, files: r.files, name: `${stem}.obj.zip` } : r;
    },
  };
  return view;
}
