// Page entry: wires the link, the core, the viewer, the views, the panel and the timeline.
// Order of a page load: read the link → load the core → show the content → apply the link's view
// → draw one frame → body[data-state] = 'ready' (or 'error' when nothing can be shown).
import { loadCore } from '../../wasm/js/core.mjs';
import { createCrowdMode } from '../views/crowd/mode.mjs';
import { createPrerollView } from '../views/preroll/view.mjs';
import { nextChange } from '../views/walk/contacts.mjs';
import { createWalkView } from '../views/walk/view.mjs';
import { createCamera } from './camera.mjs';
import { describeContent } from './content.mjs';
import { createContentSwitch } from './content-switch.mjs';
import { attachFileOpen } from './file-open.mjs';
import { attachKeymap } from './keymap.mjs';
import { createModes } from './modes.mjs';
import { createNotice } from './notice.mjs';
import { createPanel } from './panel.mjs';
import { createShareLink } from './share-link.mjs';
import { decodeHash } from './state.mjs';
import { createStore } from './store.mjs';
import { exposeTestHooks } from './test-hooks.mjs';
import { advance, createTimeline } from './timeline.mjs';
import { createUndo } from './undo-buttons.mjs';
import { Viewer } from './viewer.mjs';

const $ = (id) => document.getElementById(id);
const notice = createNotice($('notice'));
const setPageState = (s) => (document.body.dataset.state = s);
function fatal(message) {
  notice.error(message);
  setPageState('error');
}

const link = decodeHash(location.hash);
for (const p of link.problems) notice.error(`Link: ${p}.`);
if (link.problems.length) notice.error('The parts of the link that could not be read use their defaults.');
const store = createStore(link.state);
const share = createShareLink(store, notice);

let core, viewer;
try {
  core = await loadCore();
} catch (e) {
  fatal(`The Rigless core could not be loaded: ${e?.message ?? e}`);
}
try {
  if (core) viewer = new Viewer($('viewport'));
} catch (e) {
  fatal(`This browser cannot draw the scene (WebGL): ${e?.message ?? e}`);
}
if (core && viewer) await start();

async function start() {
  const setTerrain = (patch, origin) => store.set({ terrain: { ...store.get().terrain, ...patch } }, origin);
  const toggleParam = (key) => store.set({ params: { [key]: !store.get().params[key] } });
  const preroll = createPrerollView(core, viewer, document.body); // shares the scene, the camera and the timeline
  const timeline = createTimeline($('timeline'), store, () => modes.clip()); // first: the pre-roll's key strip sits on its #scrub
  const panel = createPanel(store, core.sampleNames(), { openFile: () => $('file-input').click(), frameCharacter: () => camera.frame(),
    loadGround: () => walk.loadGround(), clearStrokes: () => setTerrain({ strokes: [] }), clearTags: () => setTerrain({ tags: [] }) });
  preroll.attach(panel.gui, store, notice, $('scrub'));
  const undo = createUndo(store, notice, $('undo'), $('redo'));
  const crowd = createCrowdMode({ core, view: viewer, store, notice, gui: panel.gui, overlay: document.body,
    source: () => ({ character: viewer.character, content: contents.shownContent, get meshGround() { return walk.meshGround(); } }) });
  const walk = createWalkView({ core, view: viewer, store, notice, shown: () => {
    modes.apply();
    modes.poseDirty = true;
    if (modes.active() === walk) camera.reframeUnless((c) => walk.cameraClear(c)); // the ground may hide the figure
  } });
  const camera = createCamera(viewer, store, () => modes.active().cameraFraming());
  const modes = createModes({ store, notice, viewer, camera, walk, preroll, crowd, label: $('content-label') });
  const contents = createContentSwitch({ core, viewer, store, notice, panel, camera, modes, walk, preroll, crowd,
    ready: () => document.body.dataset.state === 'error' && setPageState('ready') });
  const files = attachFileOpen({ button: $('open-file'), input: $('file-input'), overlay: $('drop-overlay'),
    open: (file) => contents.switchTo({ kind: 'local', name: file.name }, file, 'edit') });
  $('copy-link').addEventListener('click', share.copy);

  const inPreroll = () => store.get().mode === 'preroll';
  const keys = attachKeymap({
    togglePlay: timeline.togglePlay, step: timeline.step,
    jump(by) { // the walk's contact changes; the pre-roll's key shapes
      const frame = store.get().frame;
      const f = inPreroll() ? nextChange(preroll.numbers?.keyFrames ?? [], frame, by) : walk.contactChange(frame, by);
      if (f === null) notice.info(`No ${inPreroll() ? 'key shape' : 'contact change'} ${by > 0 ? 'after' : 'before'} this frame.`);
      else timeline.seek(f);
    },
    first: () => timeline.seek(0), last: () => timeline.seek(Infinity),
    original: () => setTerrain({ show: 'original' }), adapted: () => setTerrain({ show: 'adapted' }),
    ghost: () => toggleParam('view.ghost'), markers: () => toggleParam('view.markers'),
    trails: () => toggleParam('view.trails'), compare: () => toggleParam('view.compare'),
    frame: camera.frame, undo: undo.undo, redo: undo.redo,
  });
  $('keys').addEventListener('click', keys.toggle);

  function showContentLabel(content) {
    $('content-label').textContent = describeContent(content);
    $('content-label').dataset.kind = content.kind;
    $('local-flag').hidden = content.kind !== 'local';
  }

  store.subscribe((s, changed, origin) => {
    if (changed.has('content') && origin === 'user') contents.switchTo(s.content);
    if (changed.has('content') && origin === 'history') contents.switchTo(s.content, files.file(s.content.name), 'history');
    if (changed.has('content')) showContentLabel(s.content);
    if (changed.has('clip') || changed.has('frame')) modes.poseDirty = true;
    if (changed.has('params') || changed.has('terrain')) modes.apply();
    walk.sync(s, changed);
    if (changed.has('camera') && origin !== 'camera' && s.camera) viewer.setCamera(s.camera);
    crowd.sync(s, changed);
    if (changed.has('mode') || changed.has('params') || changed.has('preroll')) modes.sync(s, changed.has('mode'));
    timeline.update(s);
    panel.update(s);
    share.schedule();
  });

  await contents.showFirst();
  const s0 = store.get();
  showContentLabel(s0.content);
  modes.apply();
  if (s0.camera) viewer.setCamera(s0.camera);
  timeline.update(s0);
  panel.update(s0);
  share.write();

  // The clock: playback, pose, render; 'ready' once the link's result is shown (the worker's comes after the first frames).
  viewer.run((dt) => {
    const s = store.get();
    const clip = modes.clip();
    if (s.playing && clip) store.set(advance(s.frame, dt, clip, s.params['view.speed'], s.loop), 'clock');
    if (modes.poseDirty) modes.pose();
  }, () => {
    if (walk.pending) return false;
    setPageState((inPreroll() ? preroll.shown : contents.shown) ? 'ready' : 'error');
    return true;
  });

  exposeTestHooks({ store, view: viewer, core, notice, walk, preroll, crowd, undo });
}
