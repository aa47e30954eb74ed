// Page entry: wires the state, the core, the walk view, the panel, the timeline and the link.
// Order of a page load: read the link → load the core → show the content → apply the link's view
// → draw one frame → body[data-state] = 'ready' (or 'error' when nothing can be shown).
import { loadCore } from '../../wasm/js/core.mjs';
import { Character } from '../views/walk/character.mjs';
import { WalkScene } from '../views/walk/scene.mjs';
import { describeContent, loadContent } from './content.mjs';
import { createNotice } from './notice.mjs';
import { createPanel } from './panel.mjs';
import { decodeHash, defaultContent, encodeState } from './state.mjs';
import { createStore } from './store.mjs';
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
  let copied = false;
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

  const clipOf = () => view.character?.info.clips[store.get().clip] ?? null;
  const timeline = createTimeline($('timeline'), store, clipOf);
  const fileInput = $('file-input');
  const panel = createPanel(store, core.sampleNames(), { openFile: () => fileInput.click(), frameCharacter });

  function frameCharacter() {
    view.frameCharacter();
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
    view.setCharacter(character);
    panel.setClips(character.info.clips);
    for (const note of character.info.notes) notice.info(note);
    followFrom = null;
    poseDirty = true;
    shown = true;
    shownContent = content;
    return true;
  }

  /** A new content replaces the view: first clip, first frame, camera framed on it. */
  async function switchTo(content, file) {
    if (await show(content, file)) {
      store.set({ content, clip: 0, frame: 0, camera: null, playing: true }, 'loaded');
      applyPose();
      frameCharacter();
      if (document.body.dataset.state === 'error') setPageState('ready');
    } else if (shownContent) {
      store.set({ content: shownContent }, 'loaded');
    }
  }

  function openLocal(file) {
    if (file) switchTo({ kind: 'local', name: file.name }, file);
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
    view.character?.setVisible({ mesh: params['view.showMesh'], skeleton: params['view.showSkeleton'] });
    view.needsRender = true;
  }

  function applyPose() {
    const character = view.character;
    if (!character) return;
    const s = store.get();
    character.setPose(s.clip, s.frame);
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
    if (changed.has('content')) showContentLabel(s.content);
    if (changed.has('clip') || changed.has('frame')) poseDirty = true;
    if (changed.has('params')) applyParams(s.params);
    if (changed.has('camera') && origin !== 'camera' && s.camera) view.setCamera(s.camera);
    timeline.update(s);
    panel.update(s);
    scheduleHashWrite();
  });

  // ---- first content: the link's, else the default sample --------------------------------------
  const wanted = store.get().content;
  if (wanted.kind === 'local')
    notice.error(`This link was made from a local file (${wanted.name}); a link cannot carry a file, so the sample is shown. Open the file to see it.`);
  else await show(wanted);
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
    if (!drawn) {
      drawn = true;
      setPageState(shown ? 'ready' : 'error');
    }
    requestAnimationFrame(tick);
  }
  requestAnimationFrame(tick);

  // Exposed for the console and the browser tests; the page itself never reads it.
  window.rigless = { store, view };
}
