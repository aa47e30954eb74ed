// The manual alignment's gizmo: three.js TransformControls on a handle that stands for
// state.preroll.align, x' = T + R s x — the handle's position is T (so a rotation turns the neutral
// about it), its rotation R (Euler order 'ZYX' in three.js is R = Rz Ry Rx, the state's X then Y then
// Z), its scale the uniform s. A drag writes the same state as the numeric controls (at most once per
// animation frame, and at the drag's end), so it goes in the link; a state change made elsewhere
// moves the handle back.
import * as THREE from 'three';
import { TransformControls } from 'three/addons/controls/TransformControls.js';

export const GIZMO_MODES = ['translate', 'rotate', 'scale'];
const RANGES = { translate: 100, scale: [0.01, 100] }; // preroll-state.mjs's bounds
// Short link numbers: 0.01° and 0.1 mm (the core's matrix is float anyway).
const round = (x, step) => Math.round(x / step) * step;
const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));

/** scene: the Viewer (app/viewer.mjs: camera, renderer, orbit controls); store: the app store. Returns { update(state), setMode(mode), controls }. */
export function createAlignGizmo(scene, store) {
  const handle = new THREE.Object3D();
  handle.name = 'pre-roll alignment handle';
  handle.rotation.order = 'ZYX';
  scene.scene.add(handle);
  const controls = new TransformControls(scene.camera, scene.renderer.domElement);
  controls.attach(handle);
  const helper = controls.getHelper();
  helper.name = 'pre-roll alignment gizmo';
  helper.visible = false;
  controls.enabled = false;
  scene.scene.add(helper);

  let scale = 1; // the state's uniform scale, to tell which axis a scale drag pulled
  let pending = 0;
  function write() {
    cancelAnimationFrame(pending);
    pending = 0;
    // A one-axis scale drag sets the uniform scale to that axis's factor.
    const factors = handle.scale.toArray();
    const pulled = factors.reduce((best, f) => (Math.abs(Math.log(f / scale)) > Math.abs(Math.log(best / scale)) ? f : best), scale);
    const e = new THREE.Euler().setFromQuaternion(handle.quaternion, 'ZYX');
    const align = {
      rotate: [e.x, e.y, e.z].map((r) => round(THREE.MathUtils.radToDeg(r), 0.01)),
      translate: handle.position.toArray().map((x) => round(clamp(x, -RANGES.translate, RANGES.translate), 1e-4)),
      scale: round(clamp(pulled, ...RANGES.scale), 1e-4),
    };
    store.set({ preroll: { ...store.get().preroll, align } });
  }
  controls.addEventListener('change', () => (scene.needsRender = true));
  controls.addEventListener('dragging-changed', (e) => (scene.controls.enabled = !e.value));
  controls.addEventListener('objectChange', () => (pending ||= requestAnimationFrame(write)));
  controls.addEventListener('mouseUp', () => pending && write());

  return {
    controls,
    /** Shown on the pre-roll view with manual alignment; follows the state unless a drag is on. */
    update(s) {
      const on = s.mode === 'preroll' && s.params['preroll.align'] === 'manual';
      helper.visible = on;
      controls.enabled = on;
      if (controls.dragging || pending) return;
      const a = s.preroll.align;
      scale = a.scale;
      handle.position.fromArray(a.translate);
      handle.rotation.set(...a.rotate.map(THREE.MathUtils.degToRad), 'ZYX');
      handle.scale.setScalar(a.scale);
      scene.needsRender = true;
    },
    setMode(mode) {
      controls.setMode(mode);
      scene.needsRender = true;
    },
  };
}
