// The walk view: the shown clip adapted onto the terrain of state.terrain, every adapt in a Web
// Worker while the page keeps drawing (only a browser without module workers adapts on the page,
// and says so); the ground drawn and painted on with the brush, the contact tracks, the metrics,
// and what is shown of the two clips (display.mjs). The input clip is the page's content
// (view.character, loaded by main.mjs); the adapted clip is put on the same asset (adapt-job.mjs).
import { Character } from './character.mjs';
import { contactChanges, createContactTracks, nextChange } from './contacts.mjs';
import { createWalkDisplay } from './display.mjs';
import { createMetrics } from './metrics.mjs';
import { adaptWalk, adaptedAsset, groundFromFile } from './adapt-job.mjs';
import { startAdaptWorker } from './adapt-client.mjs';
import { createAdaptStatus } from './adapt-status.mjs';
import { GroundView, attachBrush } from './terrain.mjs';
import { groundClear } from './framing.mjs';
import { MAX_STROKES, MAX_TAGS } from './terrain-state.mjs';

/**
 * core, view (the Viewer, app/viewer.mjs), store, notice: the page's; shown(): called when a new
 * adapted result is on screen (the page applies its parameters and poses it).
 * Returns { contentShown(content, file), sync(state, changed), show(state), setVisible(bool),
 *   cameraFraming(), contactChange(frame, by), loadGround(), meshGround(), pending, probe }.
 */
export function createWalkView({ core, view, store, notice, shown }) {
  const setTerrain = (patch, origin) => store.set({ terrain: { ...store.get().terrain, ...patch } }, origin);
  const groundInput = Object.assign(document.createElement('input'), { type: 'file', id: 'ground-input', accept: '.obj,.fbx,.glb,.gltf,.usd,.usda,.usdc,.usdz', hidden: true });
  document.body.append(groundInput);
  // adapted: { character, report } of the last adapt that succeeded for the shown content.
  const groundView = new GroundView(view.scene);
  const display = createWalkDisplay(view);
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

  /** The figure on screen (the adapted one when it is shown), posed at the state's frame. */
  function shownFigure() {
    const s = store.get();
    const shownAdapted = adapted && s.terrain.show === 'adapted';
    const character = shownAdapted ? adapted.character : view.character;
    if (character && !character.jointsModel) character.setPose(shownAdapted ? 0 : s.clip, s.frame); // a result not drawn yet
    return character;
  }

  function clearAdapted() {
    if (adapted) {
      view.scene.remove(adapted.character.group);
      adapted.character.dispose();
    }
    adapted = null;
    adaptedIn = null;
    display.set(view.character, null, null, store.get().clip);
    groundView.clear();
    tracks.update(null, 1, []);
    metrics.update(null);
  }

  /**
   * An adaptWalk result (adapt-job.mjs) for state s shown in place of the current one → { ok, error }.
   * Its clip goes on the shown content's asset: the page reads no file for it.
   */
  // The loaded ground's conversion and the warnings that the ground does not fit the clip, shown
  // once for each new set of them.
  let groundNotesShown = '';
  function noticeGround(report) {
    const lines = [
      report.groundConversion ?? '',
      ...(report.notes ?? []).filter((n) => n.startsWith('warning: the ground')).map((n) => n.slice('warning: '.length)),
    ].filter(Boolean);
    const key = lines.join('\n');
    if (key !== groundNotesShown) for (const line of lines) notice.info(line);
    groundNotesShown = key;
  }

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
    noticeGround(report);
    display.set(view.character, character, report, s.clip);
    shown();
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
        setTerrain({ kind: 'mesh', meshName: job.file.name, strokes: [] }, 'edit');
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

  return {
    /** Adapts a new content once it is shown (file: its bytes, none for a sample). */
    contentShown: adaptContent,
    /** Follows the state: changed inputs are adapted after a short pause; tags redraw the tracks. */
    sync(s, changed) {
      if ((changed.has('terrain') || changed.has('params') || changed.has('clip')) && inputsKey(s) !== adaptKey) scheduleReadapt();
      if (changed.has('terrain') && adapted) tracks.update(adapted.report, adapted.character.info.clips[0]?.frames ?? 1, s.terrain.tags);
    },
    /** Shows the state's choice of clips and overlays; visible: the walk view is the mode shown. */
    setVisible(visible) {
      display.apply(store.get().params, { active: visible, showAdapted: store.get().terrain.show === 'adapted' });
      if (groundView.mesh) groundView.mesh.visible = visible;
    },
    /** Poses the input clip, the adapted clip, the tracks' marker and the contact discs at state s's (fractional) frame. */
    show(s) {
      view.character.setPose(s.clip, s.frame);
      adapted?.character.setPose(0, s.frame);
      tracks.setFrame(s.frame);
      display.setFrame(s.frame);
      view.needsRender = true;
    },
    /** The camera on the shown figure (the adapted one when it is shown), the ground out of the way. */
    cameraFraming() {
      return view.characterFraming({ character: shownFigure(), clear: groundClear(groundView.mesh) });
    },
    /** No ground stands between `camera` ({ position, target }) and the shown figure. */
    cameraClear(camera) {
      const box = shownFigure()?.bounds();
      return !box || box.isEmpty() || groundClear(groundView.mesh)(camera, box);
    },
    /** The next (by > 0) or previous contact change of the adapted result from frame, or null. */
    contactChange(frame, by) {
      return adapted ? nextChange(contactChanges(adapted.report, adapted.character.info.clips[0]?.frames ?? 0), frame, by) : null;
    },
    loadGround: () => groundInput.click(),
    meshGround: pageMeshGround,
    /** An adapt is waiting, running, or a ground file is being read. */
    get pending() {
      return adaptPending();
    },
    /** The adapted result in numbers, for the browser tests (app/test-hooks.mjs). */
    probe: {
      get adapts() { return adapts; },
      /** Where the shown adapted result was computed: 'worker', 'page', or null (none shown). */
      get adaptedIn() { return adaptedIn; },
      /** The adapt worker is running (false: edits are adapted on the page). */
      get worker() { return adaptWorker !== null; },
      get metrics() { return adapted?.report.metrics ?? null; },
      get ranges() { return adapted ? Object.fromEntries(adapted.report.points.map((p) => [p.name, p.ranges])) : null; },
      get groundVertices() { return groundView.vertexCount; },
      /** Contact discs drawn now, compare and ghost on screen (display.mjs). */
      get display() { return display.numbers; },
      /** Adapted root (joint 0) height at a frame, or null. */
      rootY: (frame) => adapted?.character.asset.modelMatrices(0, frame)?.[13] ?? null,
    },
  };
}
