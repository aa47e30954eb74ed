// Page entry: wires the state, the core, the walk view, the panel, the timeline and the link.
// Order of a page load: read the link → load the core → show the content → apply the link's view
// → draw one frame → body[data-state] = 'ready' (or 'error' when nothing can be shown).
import { loadCore } from '../../wasm/js/core.mjs';
import { Character } from '../views/walk/character.mjs';
import { createContactTracks } from '../views/walk/contacts.mjs';
import { createMetrics } from '../views/walk/metrics.mjs';
import { WalkScene } from '../views/walk/scene.mjs';
import { createPrerollView } from '../views/preroll/view.mjs';
import { createCrowdMode } from '../views/crowd/mode.mjs';
import { defaultPreroll } from '../views/preroll/preroll-state.mjs';
import { paramList } from '../../wasm/js/params.mjs';
import { adaptWalk, adaptedAsset, groundFromFile } from '../views/walk/adapt-job.mjs';
import { startAdaptWorker } from '../views/walk/adapt-client.mjs';
import { createAdaptStatus } from '../views/walk/adapt-status.mjs';
import { GroundView, attachBrush } from '../views/walk/terrain.mjs';
import { MAX_STROKES, MAX_TAGS } from '../views/walk/terrain-state.mjs';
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

  // The pre-roll view (issue 5) shares the scene, the camera and the timeline (its frames are the clip).
  const prerollView = createPrerollView(core, view, document.body);
  const inPreroll = () => store.get().mode === 'preroll';
  const inCrowd = () => store.get().mode === 'crowd';
  const clipOf = () => (inPreroll() ? prerollView.clip() : view.character?.info.clips[store.get().clip] ?? null);
  const timeline = createTimeline($('timeline'), store, clipOf);
  const fileInput = $('file-input');
  const groundInput = Object.assign(document.createElement('input'), { type: 'file', id: 'ground-input', accept: '.obj,.fbx,.glb,.gltf', hidden: true });
  document.body.append(groundInput);
  const setTerrain = (patch, origin) => store.set({ terrain: { ...store.get().terrain, ...patch } }, origin);
  const panel = createPanel(store, core.sampleNames(), {
    openFile: () => fileInput.click(),
    frameCharacter,
    loadGround: () => groundInput.click(),
    clearStrokes: () => setTerrain({ strokes: [] }),
    clearTags: () => setTerrain({ tags: [] }),
  });
  prerollView.attach(panel.gui, store, notice, $('scrub'));

  // The crowd mode (issue 7): copies of the shown clip adapted onto the walk view's ground in workers.
  const crowdMode = createCrowdMode({ core, view, store, notice, gui: panel.gui, overlay: document.body,
    source: () => ({ character: view.character, content: shownContent, get meshGround() { return pageMeshGround(); } }) });

  // ---- the walk adapted onto the terrain (issue 4) ---------------------------------------------
  // adapted: { character, report, ground } of the last adapt that succeeded for the shown content.
  const groundView = new GroundView(view.scene);
  const metrics = createMetrics();
  const tracks = createContactTracks((tag) => {
    const tags = [...store.get().terrain.tags, tag];
    if (tags.length > MAX_TAGS) return notice.error(`At most ${MAX_TAGS} contact tags: clear some first.`);
    setTerrain({ tags });
  });
  let adapted = null;
  // The loaded ground file (terrain kind 'mesh'): meshFile { key, bytes, name } is what the worker
  // is sent; meshGround the page's own ground of it, made only when the page needs one (the crowd
  // mode, adapting without a worker).
  let meshFile = null, meshGround = null, meshGroundKey = null;
  let adaptKey = ''; // the inputs of the shown adapted result
  let adaptTimer = null;
  let adapts = 0;
  let adaptedIn = null; // 'worker' | 'page': where the shown result was computed
  const inputsKey = (s) => JSON.stringify([s.clip, { ...s.terrain, brush: 0, show: 0 }, Object.entries(s.params).filter(([k]) => k.startsWith('terrain.'))]);
  const terrainParamsOf = (s) => Object.fromEntries(Object.entries(s.params).filter(([k]) => k.startsWith('terrain.')));
  const adaptable = (s) => (view.character?.info.clips[s.clip]?.frames ?? 0) >= 2;

  /** The page's ground of meshFile, made once per file (null without one). */
  function pageMeshGround() {
    if (meshFile && meshGroundKey !== meshFile.key) {
      meshGround?.dispose();
      const g = groundFromFile(core, meshFile); // it was read once already: in the worker
      meshGround = g.ok ? g.ground : null;
      meshGroundKey = meshFile.key;
    }
    return meshGround;
  }

  function clearAdapted() {
    if (adapted) {
      view.scene.remove(adapted.character.group);
      adapted.character.dispose();
    }
    adapted = null;
    adaptedIn = null;
    groundView.clear();
    tracks.update(null, 1, []);
    metrics.update(null);
  }

  /**
   * An adaptWalk result (adapt-job.mjs) for state s shown in place of the current one → { ok, error }.
   * Its clip goes on the shown content's asset: the page reads no file for it.
   */
  function showAdapted(s, { local, report, groundMesh }, where) {
    const built = adaptedAsset(core, view.character.asset, s.clip, local);
    if (!built.ok) return { ok: false, error: `The adapted clip could not be shown: ${built.error}` };
    clearAdapted();
    const character = new Character(built.asset);
    view.scene.add(character.group);
    adapted = { character, report };
    adaptedIn = where;
    groundView.setMesh(groundMesh);
    adaptKey = inputsKey(s);
    adapts++;
    tracks.update(report, character.info.clips[0]?.frames ?? 1, store.get().terrain.tags);
    metrics.update(report);
    applyParams(store.get().params);
    poseDirty = true;
    return { ok: true };
  }

  /**
   * Adapts the shown clip onto state s's terrain (`ground`: the loaded ground file's) on this
   * thread: the fallback without a worker. On success the result replaces the shown one; on
   * failure nothing changes. → { ok, error }.
   */
  function adaptNow(s, ground = pageMeshGround()) {
    adaptWorker?.drop(); // a result still coming from the worker is older than this one
    adaptStatus.hide();
    if (!adaptable(s)) {
      clearAdapted();
      return { ok: true };
    }
    const r = adaptWalk(core, view.character.asset, { clip: s.clip, terrain: s.terrain, params: terrainParamsOf(s) }, ground);
    return r.ok ? showAdapted(s, r, 'page') : r;
  }

  /** A ground file read and adapted onto on this thread (the fallback) → { ok, error }. */
  function groundNow(file, s) {
    const g = groundFromFile(core, file);
    if (!g.ok) return g;
    const r = adaptNow(s, g.ground);
    if (!r.ok) {
      g.ground.dispose();
      return r;
    }
    meshGround?.dispose();
    meshGround = g.ground;
    meshGroundKey = file.key;
    return r;
  }

  // Every adapt runs in a Web Worker (adapt-worker.mjs) while the page keeps drawing: an edit, a
  // new content, a loaded ground file. The worker is sent the sample's name or the content file's
  // bytes, and the ground file's bytes, once each (adapt-client.mjs). Only a browser that cannot
  // run a module worker adapts on this thread (adaptNow), and the page says so.
  // A job: { kind: 'edit' | 'content' | 'ground', s (the state adapted), character, file (ground) }.
  let adaptWorker = null, wantedKey = '', clipSource = null, pendingGround = null, fileKeys = 0;
  const adaptStatus = createAdaptStatus(document.body);
  const onPageThread = (why) => {
    console.warn(`Rigless: adapting on the page instead of a worker (${why})`);
    notice.info('This browser cannot adapt in a Web Worker: the page pauses while it adapts.');
  };
  /** A job's end (its result shown or its error) → the notice, the state. */
  function finish(job, r) {
    if (job.kind === 'ground') {
      pendingGround = null;
      if (r.ok) {
        meshFile = job.file;
        setTerrain({ kind: 'mesh', meshName: job.file.name, strokes: [] }, 'loaded');
      } else notice.error(`The ground file was not loaded (${r.error}). The previous ground stays.`);
      readapt(); // edits made while it loaded
    } else if (r.ok) return;
    else if (job.kind === 'content') {
      notice.info(`${r.error} The input is shown as it is.`);
      adaptKey = inputsKey(job.s);
    } else {
      notice.error(`${r.error} The previous result stays.`);
      adaptKey = inputsKey(job.s); // not retried until the inputs change again
    }
  }
  function runAdapt(job) {
    wantedKey = inputsKey(job.s);
    if (!adaptWorker || !adaptable(job.s)) return finish(job, job.kind === 'ground' ? groundNow(job.file, job.s) : adaptNow(job.s));
    const { s } = job;
    const mesh = job.kind === 'ground' ? job.file : s.terrain.kind === 'mesh' ? meshFile : null;
    adaptStatus.show('waiting');
    adaptWorker.run({ source: clipSource, clip: s.clip, mesh, terrain: s.terrain, params: terrainParamsOf(s) }, job);
  }
  adaptWorker = startAdaptWorker({
    stage: (stage) => adaptStatus.show(stage),
    done: (m, job) => {
      adaptStatus.hide();
      // A result for a content no longer shown is dropped (a new content replaces the jobs; this is a guard).
      finish(job, job.character === view.character ? showAdapted(job.s, m, 'worker') : { ok: false, error: 'The content changed while adapting.' });
    },
    failed: (error, job) => {
      adaptStatus.hide();
      finish(job, { ok: false, error });
    },
    dropped: (job) => {
      if (job.kind !== 'ground') return;
      pendingGround = null;
      notice.info(`The ground file ${job.file.name} was not loaded: a new content came first. Load it again.`);
    },
    dead: (error, job) => {
      adaptWorker = null;
      adaptStatus.hide();
      onPageThread(error);
      wantedKey = '';
      if (job && job.kind !== 'edit') runAdapt(job); // a content's or a ground file's: edits are readapt's
      readapt();
    },
  });
  if (!adaptWorker) onPageThread('this browser cannot start a module worker');

  function readapt() {
    clearTimeout(adaptTimer);
    adaptTimer = null;
    if (pendingGround) return; // edits wait for the ground file being loaded: its end comes back here
    const s = store.get();
    const key = inputsKey(s);
    if (key === adaptKey) {
      adaptWorker?.drop();
      adaptStatus.hide();
      wantedKey = '';
      return;
    }
    if (key === wantedKey && adaptWorker?.busy) return;
    runAdapt({ kind: 'edit', s, character: view.character });
  }
  const adaptPending = () => adaptTimer !== null || !!adaptWorker?.busy || !!pendingGround;
  const scheduleReadapt = () => {
    clearTimeout(adaptTimer);
    adaptTimer = setTimeout(readapt, 150);
  };
  /** Adapt after a new content (file: its bytes, none for a sample): a failure shows the input unchanged. */
  function adaptContent(content, file) {
    clearAdapted();
    adaptKey = '';
    clipSource = content.kind === 'sample' ? { key: `sample:${content.name}`, sample: content.name } : { key: `clip:${++fileKeys}`, ...file };
    const s = store.get();
    if (adaptable(s) && s.terrain.kind === 'mesh' && !meshFile) {
      notice.error(`Terrain: the ground file '${s.terrain.meshName}' is not in this browser: load it again; showing the stairs instead.`);
      setTerrain({ kind: 'stairsUp', meshName: '' }, 'loaded');
    }
    runAdapt({ kind: 'content', s: store.get(), character: view.character });
  }

  groundInput.addEventListener('change', async () => {
    const picked = groundInput.files[0];
    groundInput.value = '';
    if (!picked) return;
    const file = { key: `ground:${++fileKeys}`, bytes: new Uint8Array(await picked.arrayBuffer()), name: picked.name };
    const s = store.get();
    pendingGround = file;
    runAdapt({ kind: 'ground', file, s: { ...s, terrain: { ...s.terrain, kind: 'mesh', meshName: file.name, strokes: [] } }, character: view.character });
  });

  attachBrush(view, groundView, () => store.get().terrain.brush, (dabs) => {
    const strokes = [...store.get().terrain.strokes, ...dabs];
    if (strokes.length > MAX_STROKES) notice.error(`At most ${MAX_STROKES} brush dabs: the oldest are dropped.`);
    setTerrain({ strokes: strokes.slice(-MAX_STROKES) });
  });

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
    adaptContent(content, r.file);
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
    const showAdapted = !!adapted && store.get().terrain.show === 'adapted';
    view.character?.setVisible({ mesh: params['view.showMesh'] && !showAdapted, skeleton: params['view.showSkeleton'] && !showAdapted });
    adapted?.character.setVisible({ mesh: params['view.showMesh'] && showAdapted, skeleton: params['view.showSkeleton'] && showAdapted });
    if (inPreroll() || inCrowd()) for (const c of [view.character, adapted?.character]) c?.setVisible({ mesh: false, skeleton: false });
    if (groundView.mesh) groundView.mesh.visible = !inPreroll() && !inCrowd();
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
    adapted?.character.setPose(0, s.frame);
    tracks.setFrame(s.frame);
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
    if (changed.has('params') || changed.has('terrain')) applyParams(s.params);
    if ((changed.has('terrain') || changed.has('params') || changed.has('clip')) && inputsKey(s) !== adaptKey) scheduleReadapt();
    if (changed.has('terrain') && adapted) tracks.update(adapted.report, adapted.character.info.clips[0]?.frames ?? 1, s.terrain.tags);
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
    if (!drawn && !adaptPending()) { // 'ready' once the link's result is shown (the worker's comes after the first frames)
      drawn = true;
      setPageState((inPreroll() ? prerollView.shown : shown) ? 'ready' : 'error');
    }
    requestAnimationFrame(tick);
  }
  requestAnimationFrame(tick);

  // Exposed for the console and the browser tests; the page itself never reads it.
  window.rigless = { store, view };
  // The adapted result in numbers, for the browser tests: kept to what they read.
  window.__rigless = {
    get adapts() { return adapts; },
    get pending() { return adaptPending(); },
    /** Where the shown adapted result was computed: 'worker', 'page', or null (none shown). */
    get adaptedIn() { return adaptedIn; },
    /** Files the page's own core has read (a clip file once, for its view; adapted results none). */
    get filesRead() { return core.filesRead; },
    /** The adapt worker is running (false: edits are adapted on the page). */
    get worker() { return adaptWorker !== null; },
    get metrics() { return adapted?.report.metrics ?? null; },
    get ranges() { return adapted ? Object.fromEntries(adapted.report.points.map((p) => [p.name, p.ranges])) : null; },
    get groundVertices() { return groundView.vertexCount; },
    /** The shown pre-roll frame's deviation numbers (see web/views/preroll/view.mjs), or null. */
    get preroll() { return prerollView.numbers; },
    /** The crowd run (web/views/crowd/mode.mjs: progress, agents, instances), or null. */
    get crowd() { return crowdMode.numbers; },
    /** World joint j of crowd agent i at clip frame f, or null. */
    crowdJoint: (i, f, j) => crowdMode.joint(i, f, j),
    /** Adapted root (joint 0) height at a frame, or null. */
    rootY: (frame) => adapted?.character.asset.modelMatrices(0, frame)?.[13] ?? null,
  };
}
