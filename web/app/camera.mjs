// The camera in the state: every orbit is stored (rounded, and the view set to exactly that, so
// a link redraws the same picture); framing asks the mode shown; following moves the camera with
// the character's root.
import { round } from './share-link.mjs';

/** viewer, store: the page's; framing(): the shown mode's camera { position, target }, or null. */
export function createCamera(viewer, store, framing) {
  let followFrom = null; // root position the camera last followed, model space
  let framed = null; // the camera frame() last set, while nothing has moved it since
  function save() {
    const c = viewer.getCamera();
    const camera = { position: c.position.map((x) => round(x, 4)), target: c.target.map((x) => round(x, 4)) };
    viewer.setCamera(camera);
    store.set({ camera }, 'camera');
  }
  viewer.controls.addEventListener('change', save);
  return {
    save,
    /** Frames the mode shown (else the character) and stores the camera. */
    frame() {
      const f = framing() || viewer.characterFraming();
      if (f) viewer.setCamera(f);
      save();
      framed = JSON.stringify(store.get().camera);
    },
    /**
     * Frames again when the camera is still where frame() put it and clear(camera) fails: what
     * came after the framing (the adapted result's ground) hides the figure from it.
     */
    reframeUnless(clear) {
      const c = store.get().camera;
      if (framed !== null && c && JSON.stringify(c) === framed && !clear(c)) this.frame();
    },
    /** With on, moves the camera along the ground by the root's move since the last call. */
    follow(root, on) {
      if (root && on && followFrom) {
        const delta = root.clone().sub(followFrom).setY(0);
        if (delta.lengthSq() > 0) {
          viewer.translateCamera(delta);
          save();
        }
      }
      followFrom = root;
    },
    /** A new content: nothing to follow from. */
    forget: () => (followFrom = null),
  };
}
