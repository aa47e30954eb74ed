// The mode the state shows (walk, pre-roll, crowd): which view is visible, and that view drawn at
// the state's frame. The walk view's character follows the clip; the pre-roll's frames are its own.
import { paramList } from '../../wasm/js/params.mjs';
import { defaultPreroll } from '../views/preroll/preroll-state.mjs';
import { describeContent } from './content.mjs';
import { lastFrame } from './timeline.mjs';

/**
 * store, notice, viewer, camera (camera.mjs): the page's; walk, preroll, crowd: the views;
 * label: the element naming what is shown.
 * Returns { active(), clip(), apply(), sync(state, modeChanged), start(), pose(), poseDirty }.
 */
export function createModes({ store, notice, viewer, camera, walk, preroll, crowd, label }) {
  const views = { walk, preroll, crowd };
  const mode = () => store.get().mode;
  const modes = {
    poseDirty: true,
    /** The view of the mode shown. */
    active: () => views[mode()],
    /** The clip the timeline plays: the pre-roll's, else the shown character's. */
    clip: () => (mode() === 'preroll' ? preroll.clip() : viewer.character?.info.clips[store.get().clip] ?? null),

    /** Shows the mode's view and the state's parameters in it. */
    apply() {
      const s = store.get();
      walk.setVisible(s.mode === 'walk');
      preroll.setVisible(s.mode === 'preroll');
      document.body.dataset.mode = s.mode; // the walk view's overlays give way (preroll.css)
      label.textContent = s.mode === 'preroll' ? `pre-roll: ${s.params['preroll.shape']} sample` : describeContent(s.content);
      viewer.needsRender = true;
    },

    /** Pre-roll mode: rebuilds when its inputs changed (a failure keeps the previous result); frames a new mode. */
    sync(s, modeChanged) {
      if (s.mode === 'preroll') {
        const r = preroll.sync(s);
        if (!r.ok) notice.error(`${r.error} The previous result stays.`);
        const frame = Math.min(r.frame ?? s.frame, lastFrame(preroll.clip())); // N changed: a shot frame keeps its label
        if (preroll.shown && frame !== s.frame) queueMicrotask(() => store.set({ frame }, 'loaded')); // … or N shrank
      }
      if (modeChanged) {
        modes.apply();
        if (!s.camera) camera.frame();
      }
      modes.poseDirty = true;
    },

    /** A link in pre-roll mode: its parameters, else (they fail) the defaults. */
    start() {
      if (mode() !== 'preroll') return;
      const r = preroll.sync(store.get());
      if (r.ok) return;
      notice.error(`${r.error} Using the default pre-roll parameters and edits.`);
      store.set({ params: Object.fromEntries(paramList().filter((d) => d.group === 'preroll').map((d) => [d.key, d.default])), preroll: defaultPreroll() }, 'loaded');
    },

    /** Draws the mode's view at the state's frame; the walk's camera follows the root when asked. */
    pose() {
      const s = store.get();
      if (s.mode !== 'walk') {
        if (s.mode === 'preroll') preroll.show(s);
        else crowd.show();
        modes.poseDirty = false;
        return;
      }
      const character = viewer.character;
      if (!character) return;
      walk.show(s);
      modes.poseDirty = false;
      camera.follow(character.rootPosition(), s.params['view.follow']);
    },
  };
  return modes;
}
