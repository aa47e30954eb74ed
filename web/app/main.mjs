// Page entry: wires the state, the core, the walk view, the panel, the timeline and the link.
// Order of a page load: read the link → load the core → show the content → apply the link's view
// → draw one frame → body[data-state] = 'ready' (or 'error' when nothing can be shown).
import { loadCore } from '../../wasm/js/core.mjs';
import { Character } from '../views/walk/character.mjs';
import { WalkScene } from '../views/walk/scene.mjs';
import { nextChange } from '../views/walk/contacts.mjs';
import { createWalkView } from '../views/walk/view.mjs';
import { createPrerollView } from '../views/preroll/view.mjs';
import { createCrowdMode } from '../views/crowd/mode.mjs';
import { defaultPreroll } from '../views/preroll/preroll-state.mjs';
import { paramList } from '../../wasm/js/params.mjs';
import { describeContent, loadContent } from './content.mjs';
import { attachKeymap } from './keymap.mjs';
import { createNotice } from './notice.mjs';
import { createPanel } from './panel.mjs';
import { decodeHash, defaultContent, encodeState } from './state.mjs';
import { createStore } from './store.mjs';
import { exposeTestHooks } from './test-hooks.mjs';
import { createUndo } from './undo-buttons.mjs';
import { advance, createTimeline, lastFrame } from './timeline.mjs';

const HASH_WRITE_MS = 250; // browsers throttle replaceState; playback changes the frame every tick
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

// ---- the share link: the hash is the state, encoded --------------------------------------------
const round = (x, digits) => Number(x.toFixed(digits));
let hashTimer = null;
let lastHashWrite = -Infinity;
function writeHash() {
  clearTimeout(hashTimer);
  hashTimer = null;
  lastHashWrite = performance.now();
  const s = store.get();
  history.replaceState(null, '', '#' + encodeState({ ...s, frame: round(s.frame, 3) }));
}
function scheduleHashWrite() {
  if (hashTimer) return;
  const wait = lastHashWrite + HASH_WRITE_MS - performance.now();
  if (wait <= 0) writeHash();
  else hashTimer = setTimeout(writeHash, wait);
}

async function copyLink() {
  writeHash();
  const url = location.href;
  let copied;
  try {
    await navigator.clipboard.writeText(url);
    copied = true;
  } catch {
    const area = Object.assign(document.createElement('textarea'), { value: url });
    document.body.append(area);
    area.select();
    copied = document.execCommand('copy');
    area.remove();
  }
  if (!copied) notice.info(`Copy this link: ${url}`);
  else if (store.get().content.kind === 'local') notice.info('Link copied. It cannot carry the local file: whoever opens it sees the sample.');
  else notice.info('Link copied.');
}

// ---- core and view ---------------------------------------------------------------------------
let core, view;
try {
  core = await loadCore();
} catch (e) {
  fatal(`The Rigless core could not be loaded: ${e?.message ?? e}`);
}
try {
  if (core) view = new WalkScene($('viewport'));
} catch (e) {
  fatal(`This browser cannot draw the scene (WebGL): ${e?.message ?? e}`);
}
if (core && view) await start();

async function start() {
  let poseDirty = true;
  let followFrom = null; // root position the camera last followed, model space
  let loads = 0;
  let shown = false; // some content is on screen
  let shownContent = null; // … and this is its descriptor

  // The pre-roll view (issue 5) shares the scene, the camera and the timeline (its frames are the clip).
  const prerollView = createPrerollView(core, view, document.body);
  const inPreroll = () => store.get().mode === 'preroll';
  const inCrowd = () => store.get().mode === 'crowd';
  const clipOf = () => (inPreroll() ? prerollView.clip() : view.character?.info.clips[store.get().clip] ?? null);
  const timeline = createTimeline($('timeline'), store, clipOf);
  const fileInput = $('file-input');
  const setTerrain = (patch, origin) => store.set({ terrain: { ...store.get().terrain, ...patch } }, origin);
  const panel = createPanel(store, core.sampleNames(), {
    openFile: () => fileInput.click(),
    frameCharacter,
    loadGround: () => walk.loadGround(),
    clearStrokes: () => setTerrain({ strokes: [] }),
    clearTags: () => setTerrain({ tags: [] }),
  });
  prerollView.attach(panel.gui, store, notice, $('scrub'));
  const undo = createUndo(store, notice, $('undo'), $('redo'));

  // The crowd mode (issue 7): copies of the shown clip adapted onto the walk view's ground in workers.
  const crowdMode = createCrowdMode({ core, view, store, notice, gui: panel.gui, overlay: document.body,
    source: () => ({ character: view.character, content: shownContent, get meshGround() { return walk.meshGround(); } }) });

  // The walk view: the clip adapted onto the terrain, in a worker (web/views/walk/view.mjs).
  const walk = createWalkView({ core, view, store, notice, shown: () => {
    applyParams(store.get().params);
    poseDirty = true;
  } });

  function frameCharacter() {
    const framing = (inPreroll() && prerollView.cameraFraming()) || (inCrowd() && crowdMode.cameraFraming());
    if (framing) view.setCamera(framing);
    else view.frameCharacter();
    storeCamera();
  }
  // The view shows exactly what the state holds (rounded), so a link redraws the same picture.
  function storeCamera() {
    const c = view.getCamera();
    const camera = { position: c.position.map((x) => round(x, 4)), target: c.target.map((x) => round(x, 4)) };
    view.setCamera(camera);
    store.set({ camera }, 'camera');
  }
  view.controls.addEventListener('change', storeCamera);

  const toggleParam = (key) => store.set({ params: { [key]: !store.get().params[key] } });
  const keys = attachKeymap({
    togglePlay: timeline.togglePlay,
    step: timeline.step,
    jump(by) { // the walk's contact changes; the pre-roll's key shapes
      const frame = store.get().frame;
      const f = inPreroll() ? nextChange(prerollView.numbers?.keyFrames ?? [], frame, by) : walk.contactChange(frame, by);
      if (f === null) notice.info(`No ${inPreroll() ? 'key shape' : 'contact change'} ${by > 0 ? 'after' : 'before'} this frame.`);
      else timeline.seek(f);
    },
    first: () => timeline.seek(0),
    last: () => timeline.seek(Infinity),
    original: () => setTerrain({ show: 'original' }),
    adapted: () => setTerrain({ show: 'adapted' }),
    ghost: () => toggleParam('view.ghost'),
    markers: () => toggleParam('view.markers'),
    trails: () => toggleParam('view.trails'),
    compare: () => toggleParam('view.compare'),
    frame: frameCharacter,
    undo: undo.undo,
    redo: undo.redo,
  });
  $('keys').addEventListener('click', keys.toggle);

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
    await view.renderer.compileAsync(character.group, view.camera, view.scene).catch(() => {});
    if (ticket !== loads) {
      character.dispose();
      return false;
    }
    view.setCharacter(character);
    panel.setClips(character.info.clips);
    for (const note of character.info.notes) notice.info(note);
    followFrom = null;
    poseDirty = true;
    shown = true;
    shownContent = content;
    walk.contentShown(content, r.file);
    return true;
  }

  /**
   * A new content replaces the view: first clip, first frame, camera framed on it. origin: the
   * store's for that ('edit': a file the user opened); an undo or redo ('history') keeps its clip,
   * the frame and the camera.
   */
  async function switchTo(content, file, origin = 'loaded') {
    const s = store.get();
    if (await show(content, file)) {
      if (origin === 'history') {
        const clips = view.character.info.clips;
        const clip = s.clip < clips.length ? s.clip : 0;
        store.set({ content, clip, frame: Math.min(store.get().frame, lastFrame(clips[clip])) }, 'loaded');
      } else store.set({ content, clip: 0, frame: 0, camera: null, playing: true }, origin);
      applyPose();
      if (origin !== 'history') frameCharacter();
      if (document.body.dataset.state === 'error') setPageState('ready');
    } else if (shownContent) {
      store.set({ content: shownContent }, 'loaded');
    }
  }

  const localFiles = new Map(); // name → File of the local files opened: an undo may show one again
  function openLocal(file) {
    if (!file) return;
    localFiles.set(file.name, file);
    switchTo({ kind: 'local', name: file.name }, file, 'edit');
  }
  $('open-file').addEventListener('click', () => fileInput.click());
  fileInput.addEventListener('change', () => {
    openLocal(fileInput.files[0]);
    fileInput.value = ''; // choosing the same file again is a change too
  });
  $('copy-link').addEventListener('click', copyLink);
  const overlay = $('drop-overlay');
  window.addEventListener('dragover', (e) => {
    e.preventDefault();
    overlay.hidden = false;
  });
  window.addEventListener('dragleave', (e) => e.relatedTarget === null && (overlay.hidden = true));
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    overlay.hidden = true;
    openLocal(e.dataTransfer?.files?.[0]);
  });

  function showContentLabel(content) {
    $('content-label').textContent = describeContent(content);
    $('content-label').dataset.kind = content.kind;
    $('local-flag').hidden = content.kind !== 'local';
  }

  function applyParams(params) {
    walk.apply(params, !inPreroll() && !inCrowd());
    prerollView.setVisible(inPreroll());
    document.body.dataset.mode = store.get().mode; // the walk view's overlays give way (preroll.css)
    $('content-label').textContent = inPreroll() ? `pre-roll: ${params['preroll.shape']} sample` : describeContent(store.get().content);
    view.needsRender = true;
  }

  /** Pre-roll mode: rebuilds when its inputs changed (a failure keeps the previous result); frames a new mode. */
  function syncPreroll(s, modeChanged) {
    if (s.mode === 'preroll') {
      const r = prerollView.sync(s);
      if (!r.ok) notice.error(`${r.error} The previous result stays.`);
      const frame = Math.min(r.frame ?? s.frame, lastFrame(prerollView.clip())); // N changed: a shot frame keeps its label
      if (prerollView.shown && frame !== s.frame) queueMicrotask(() => store.set({ frame }, 'loaded')); // … or N shrank
    }
    if (modeChanged) {
      applyParams(s.params);
      if (!s.camera) frameCharacter();
    }
    poseDirty = true;
  }
  /** A link in pre-roll mode: its parameters, else (they fail) the defaults. */
  function startPreroll() {
    const r = prerollView.sync(store.get());
    if (r.ok) return;
    notice.error(`${r.error} Using the default pre-roll parameters and edits.`);
    store.set({ params: Object.fromEntries(paramList().filter((d) => d.group === 'preroll').map((d) => [d.key, d.default])), preroll: defaultPreroll() }, 'loaded');
  }

  function applyPose() {
    if (inPreroll() || inCrowd()) {
      if (inPreroll()) prerollView.show(store.get());
      else crowdMode.show();
      poseDirty = false;
      return;
    }
    const character = view.character;
    if (!character) return;
    const s = store.get();
    character.setPose(s.clip, s.frame);
    walk.pose(s.frame);
    poseDirty = false;
    view.needsRender = true;
    const root = character.rootPosition();
    if (root && s.params['view.follow'] && followFrom) {
      const delta = root.clone().sub(followFrom).setY(0);
      if (delta.lengthSq() > 0) {
        view.translateCamera(delta);
        storeCamera();
      }
    }
    followFrom = root;
  }

  store.subscribe((s, changed, origin) => {
    if (changed.has('content') && origin === 'user') switchTo(s.content);
    if (changed.has('content') && origin === 'history') switchTo(s.content, localFiles.get(s.content.name), 'history');
    if (changed.has('content')) showContentLabel(s.content);
    if (changed.has('clip') || changed.has('frame')) poseDirty = true;
    if (changed.has('params') || changed.has('terrain')) applyParams(s.params);
    walk.sync(s, changed);
    if (changed.has('camera') && origin !== 'camera' && s.camera) view.setCamera(s.camera);
    crowdMode.sync(s, changed);
    if (changed.has('mode') || changed.has('params') || changed.has('preroll')) syncPreroll(s, changed.has('mode'));
    timeline.update(s);
    panel.update(s);
    scheduleHashWrite();
  });

  // ---- first content: the link's, else the default sample --------------------------------------
  const wanted = store.get().content;
  if (wanted.kind === 'local')
    notice.error(`This link was made from a local file (${wanted.name}); a link cannot carry a file, so the sample is shown. Open the file to see it.`);
  else await show(wanted);
  await prerollView.fetchShapes(store.get()); // a link's shapes by URL (what fails, the pre-roll's notice names)
  if (store.get().mode === 'preroll') startPreroll();
  if (shown) crowdMode.sync(store.get(), new Set(['mode'])); // a link in crowd mode runs its crowd
  if (shown) {
    const s = store.get();
    const clips = view.character.info.clips;
    const clip = s.clip < clips.length ? s.clip : 0;
    if (clips.length && clip !== s.clip) notice.error(`Link: clip ${s.clip} does not exist in this content (it has ${clips.length}); showing clip 0.`);
    const last = lastFrame(clips[clip]);
    if (clips.length && s.frame > last) notice.error(`Link: frame ${s.frame} is past the clip's last frame ${last}; showing frame ${last}.`);
    store.set({ clip, frame: Math.min(s.frame, last) }, 'loaded');
    applyPose();
    if (!s.camera) frameCharacter();
  } else {
    const fallback = defaultContent();
    if (wanted.kind !== fallback.kind || wanted.name !== fallback.name) {
      if (wanted.kind !== 'local') notice.error(`Showing the built-in sample '${fallback.name}' instead.`);
      await show(fallback);
      store.set({ content: fallback, clip: 0, frame: 0, camera: null }, 'loaded');
      if (shown) {
        applyPose();
        frameCharacter();
      }
    }
  }
  const s0 = store.get();
  showContentLabel(s0.content);
  applyParams(s0.params);
  if (s0.camera) view.setCamera(s0.camera);
  timeline.update(s0);
  panel.update(s0);
  writeHash();

  // ---- the clock: playback, pose, render -------------------------------------------------------
  let previous = performance.now();
  let drawn = false;
  function tick(now) {
    // rAF times can precede the performance.now() taken before the first frame; a hidden tab must
    // not jump far ahead.
    const dt = Math.min(0.1, Math.max(0, (now - previous) / 1000));
    previous = now;
    const s = store.get();
    const clip = clipOf();
    if (s.playing && clip) store.set(advance(s.frame, dt, clip, s.params['view.speed'], s.loop), 'clock');
    if (poseDirty) applyPose();
    if (view.controls.enableDamping) view.controls.update();
    if (view.needsRender || !drawn) view.render();
    if (!drawn && !walk.pending) { // 'ready' once the link's result is shown (the worker's comes after the first frames)
      drawn = true;
      setPageState((inPreroll() ? prerollView.shown : shown) ? 'ready' : 'error');
    }
    requestAnimationFrame(tick);
  }
  requestAnimationFrame(tick);

  exposeTestHooks({ store, view, core, walk, preroll: prerollView, crowd: crowdMode, undo });
}
