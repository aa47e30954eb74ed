// Putting content on screen: a sample or a file loaded into a Character for the viewer, a new
// content replacing the shown one (first clip, first frame, camera framed), and the page's first
// content (the link's, else the default sample).
import { Character } from '../views/walk/character.mjs';
import { loadContent } from './content.mjs';
import { defaultContent } from './state.mjs';
import { lastFrame } from './timeline.mjs';

/**
 * core, viewer, store, notice, panel, camera, modes: the page's; walk, preroll, crowd: the views;
 * ready(): the page is showing content again after an error.
 * Returns { switchTo(content, file, origin), showFirst(), shown, shownContent }.
 */
export function createContentSwitch({ core, viewer, store, notice, panel, camera, modes, walk, preroll, crowd, ready }) {
  let loads = 0;
  const self = {
    shown: false, // some content is on screen
    shownContent: null, // … and this is its descriptor

    /**
     * A new content replaces the view: first clip, first frame, camera framed on it. origin: the
     * store's for that ('edit': a file the user opened); an undo or redo ('history') keeps its clip,
     * the frame and the camera.
     */
    async switchTo(content, file, origin = 'loaded') {
      const s = store.get();
      if (await show(content, file)) {
        if (origin === 'history') {
          const clips = viewer.character.info.clips;
          const clip = s.clip < clips.length ? s.clip : 0;
          store.set({ content, clip, frame: Math.min(store.get().frame, lastFrame(clips[clip])) }, 'loaded');
        } else store.set({ content, clip: 0, frame: 0, camera: null, playing: true }, origin);
        modes.pose();
        if (origin !== 'history') camera.frame();
        ready();
      } else if (self.shownContent) {
        store.set({ content: self.shownContent }, 'loaded');
      }
    },

    /** The link's content, clip and frame (what does not exist is said and replaced), else the default sample. */
    async showFirst() {
      const wanted = store.get().content;
      if (wanted.kind === 'local')
        notice.error(`This link was made from a local file (${wanted.name}); a link cannot carry a file, so the sample is shown. Open the file to see it.`);
      else await show(wanted);
      await preroll.fetchShapes(store.get()); // a link's shapes by URL (what fails, the pre-roll's notice names)
      modes.start();
      if (self.shown) crowd.sync(store.get(), new Set(['mode'])); // a link in crowd mode runs its crowd
      if (self.shown) {
        const s = store.get();
        const clips = viewer.character.info.clips;
        const clip = s.clip < clips.length ? s.clip : 0;
        if (clips.length && clip !== s.clip) notice.error(`Link: clip ${s.clip} does not exist in this content (it has ${clips.length}); showing clip 0.`);
        const last = lastFrame(clips[clip]);
        if (clips.length && s.frame > last) notice.error(`Link: frame ${s.frame} is past the clip's last frame ${last}; showing frame ${last}.`);
        store.set({ clip, frame: Math.min(s.frame, last) }, 'loaded');
        modes.pose();
        if (!s.camera) camera.frame();
        return;
      }
      const fallback = defaultContent();
      if (wanted.kind === fallback.kind && wanted.name === fallback.name) return;
      if (wanted.kind !== 'local') notice.error(`Showing the built-in sample '${fallback.name}' instead.`);
      await show(fallback);
      store.set({ content: fallback, clip: 0, frame: 0, camera: null }, 'loaded');
      if (self.shown) {
        modes.pose();
        camera.frame();
      }
    },
  };

  /** Loads content and shows it; on failure the notice says why and the previous content stays. */
  async function show(content, file) {
    const ticket = ++loads;
    document.body.dataset.loading = 'true';
    const r = await loadContent(core, content, file);
    if (ticket === loads) delete document.body.dataset.loading;
    if (!r.ok) {
      notice.error(r.error);
      return false;
    }
    if (ticket !== loads) {
      r.asset.dispose(); // a newer load has started
      return false;
    }
    const character = new Character(r.asset);
    // Its shaders compiled off this thread where the browser can (KHR_parallel_shader_compile):
    // a new skeleton is a new skinning program, which blocks the page for its first frame.
    await viewer.renderer.compileAsync(character.group, viewer.camera, viewer.scene).catch(() => {});
    if (ticket !== loads) {
      character.dispose();
      return false;
    }
    viewer.setCharacter(character);
    panel.setClips(character.info.clips);
    for (const note of character.info.notes) notice.info(note);
    camera.forget();
    modes.poseDirty = true;
    self.shown = true;
    self.shownContent = content;
    walk.contentShown(content, r.file);
    return true;
  }

  return self;
}
