// The pre-roll view's editing controls in the panel (lil-gui folder 'Pre-roll edits'): shapes loaded
// from local files or http(s) URLs (a link carries the URLs only), the manual alignment of the neutral,
// the Poisson route's intermediate shapes (propose, take a rig-route frame, a file or a URL; move,
// remove), Pose Fix of the rig route's key poses, and the downloads. Controls only write state.preroll
// (preroll-state.mjs); what is selected for editing is not part of the result, so it stays here.
// Frames are shown as the timeline numbers them (−N … −1 before a shot, timeline.mjs frameLabel).
import { urlProblem } from '../../app/content.mjs';
import { frameLabel } from '../../app/timeline.mjs';
import { encodeState, MAX_HASH_CHARS } from '../../app/state.mjs';
import { GIZMO_MODES } from './gizmo.mjs';
import { localShapes, MAX_VIA, SHAPES, setFix } from './preroll-state.mjs';
import { fetchShape, loadedEnds, urlName } from './shapes.mjs';

/** What an intermediate shape is, for labels: 'rig frame 6', 'file arm.obj', 'url arm.obj', 'proposed'. */
export const viaLabel = (v) => (v.source === 'rig' ? `rig frame ${v.at}` : v.source === 'file' ? `file ${v.name}` : v.source === 'url' ? `url ${urlName(v.url)}` : 'proposed');

export function download(bytes, name, type) {
  const url = URL.createObjectURL(new Blob([bytes], { type }));
  const a = Object.assign(document.createElement('a'), { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/**
 * gui: the panel's lil-gui; store: the app store; view: the pre-roll view (proposal, rigNames,
 * rigKeyCount, loadShape, loadIntermediate, gizmo, exportGlb, exportObj); notice: the page's notice.
 * Returns { update(state), select({ joint?, key?, via? }) }.
 */
export function createPrerollControls(gui, store, view, notice) {
  const folder = gui.addFolder('Pre-roll edits');
  folder.domElement.id = 'preroll-edits';
  const get = () => store.get().preroll;
  const setPreroll = (patch, extra = {}) => store.set({ preroll: { ...get(), ...patch }, ...extra });
  const tag = (c, name) => ((c.domElement.dataset.edit = name), c);
  /** The timeline's number of frame index f (view.clip(): −N … −1 into a shot's frame 0). */
  const label = (f) => frameLabel(view.clip(), f);

  // ---- shapes from local files or URLs (preroll.shape = 'file') -----------------------------------
  const urls = { neutral: '', target: '', via: '' }; // the panel's URL fields
  const urlCtls = [];
  const loadFolder = folder.addFolder('Shapes from files or URLs');
  /** A shape now loaded as `which` (r: loadShape's answer): with both ends loaded it becomes the state's (the link's URLs / names). */
  function took(which, r) {
    const ends = loadedEnds();
    const other = which === 'neutral' ? 'target' : 'neutral';
    if (!ends[other]) return notice.info(`${r.name} is the ${which}${r.dropped ? ' (the loaded target has another topology)' : ''}; now load the ${other} (same topology).`);
    const files = Object.fromEntries(SHAPES.map((w) => [w, ends[w].url ? '' : ends[w].name]));
    const linked = Object.fromEntries(SHAPES.map((w) => [w, ends[w].url]));
    if (SHAPES.some((w) => !ends[w].url)) notice.info('A link cannot carry local files: whoever opens it is told to load them (a shape by URL is in the link).');
    setPreroll({ files, urls: linked }, { params: { 'preroll.shape': 'file' }, frame: 0 });
    warnLongLink();
  }
  /** URLs make the link longer: say so when it passes what a page reads. */
  function warnLongLink() {
    const n = encodeState(store.get()).length + 1;
    if (n > MAX_HASH_CHARS) notice.error(`The link is now ${n} characters long, more than the ${MAX_HASH_CHARS} a page reads: use shorter URLs.`);
  }
  /** Fetches a URL typed in the panel → { ok, bytes, name } or null (the notice says why; nothing changes). */
  async function fetchTyped(what, url) {
    const problem = urlProblem(url);
    const f = problem ? { ok: false, error: `URL: ${problem}` } : await fetchShape(url);
    if (f.ok) return f;
    notice.error(`${what} ${f.error}. The previous result stays.`);
    return null;
  }
  for (const which of SHAPES) {
    const input = Object.assign(document.createElement('input'), { type: 'file', accept: '.obj,.fbx,.glb,.gltf,.usd,.usda,.usdc,.usdz', hidden: true, id: `preroll-${which}-input` });
    document.body.append(input);
    input.addEventListener('change', async () => {
      const file = input.files[0];
      input.value = '';
      if (!file) return;
      const r = view.loadShape(which, new Uint8Array(await file.arrayBuffer()), file.name);
      if (!r.ok) return notice.error(`${which} ${file.name}: ${r.error}. The previous shapes stay.`);
      took(which, r);
    });
    tag(loadFolder.add({ load: () => input.click() }, 'load').name(`Load ${which}…`), `load.${which}`);
    urlCtls.push(tag(loadFolder.add(urls, which).name(`${which} URL`), `url.${which}`).onFinishChange(async (typed) => {
      const url = typed.trim();
      if (!url) return;
      const f = await fetchTyped(which, url);
      if (!f) return;
      const r = view.loadShape(which, f.bytes, f.name, url);
      if (!r.ok) return notice.error(`${which} ${url}: ${r.error}. The previous shapes stay.`);
      took(which, r);
    }));
  }

  // ---- manual alignment (preroll.align = 'manual') ----------------------------------------------
  const align = { rx: 0, ry: 0, rz: 0, tx: 0, ty: 0, tz: 0, scale: 1 };
  const alignFolder = folder.addFolder('Manual alignment');
  const writeAlign = () => setPreroll({ align: { rotate: [align.rx, align.ry, align.rz], translate: [align.tx, align.ty, align.tz], scale: align.scale } });
  const alignCtls = [
    ['rx', 'rotate X (°)', -180, 180, 1], ['ry', 'rotate Y (°)', -180, 180, 1], ['rz', 'rotate Z (°)', -180, 180, 1],
    ['tx', 'move X (m)', -5, 5, 0.01], ['ty', 'move Y (m)', -5, 5, 0.01], ['tz', 'move Z (m)', -5, 5, 0.01],
    ['scale', 'scale', 0.1, 10, 0.01],
  ].map(([k, name, lo, hi, step]) => tag(alignFolder.add(align, k, lo, hi, step).name(name).onChange(writeAlign), `align.${k}`));
  const gizmo = { mode: 'translate' }; // the TransformControls' handle on the neutral: what a drag does
  tag(alignFolder.add(gizmo, 'mode', GIZMO_MODES).name('gizmo').onChange((m) => view.gizmo?.setMode(m)), 'align.gizmo');

  // ---- intermediate shapes of the Poisson route ---------------------------------------------------
  const via = { selected: -1, frame: 1, propose, fromRig, fromFile: () => viaInput.click(), remove };
  const viaFolder = folder.addFolder('Intermediate shapes (Poisson)');
  function addVia(entry, extra) {
    const list = get().via;
    if (list.length >= MAX_VIA) return notice.error(`At most ${MAX_VIA} intermediate shapes: remove one first.`);
    via.selected = list.length;
    setPreroll({ via: [...list, entry] }, extra);
  }
  function propose() {
    const r = view.proposal(store.get());
    if (!r.ok) return notice.error(`No intermediate shape proposed: ${r.error}`);
    addVia({ source: 'proposed', frame: r.frame });
    notice.info(`Proposed intermediate shape at frame ${label(r.frame)}, the frame of the largest area deviation fitted rigidly: p95 ${r.areaP95Before.toFixed(3)} as interpolated, ${r.areaP95After.toFixed(3)} fitted.`);
  }
  function fromRig() {
    const s = store.get();
    const f = Math.round(s.frame);
    if (!view.rigNames) return notice.error('Show the rig route first (route: rig): its frames are the shapes to take.');
    const problem = viaFrameProblem(s, f, false);
    if (problem) return notice.error(problem);
    addVia({ source: 'rig', at: f, frame: f }, { params: { 'preroll.method': 'poisson' } });
    notice.info(`Rig-route frame ${label(f)} is now an intermediate shape of the Poisson route (shown).`);
  }
  /** Frame index f can take a new intermediate shape (taken: one there already is in the way) → '' or why not. */
  function viaFrameProblem(s, f, taken = true) {
    if (!(f > s.params['preroll.hold'] && f < s.params['preroll.frames'])) return `Pick a frame between the hold (${label(s.params['preroll.hold'])}) and the target (${label(s.params['preroll.frames'])}) first.`;
    return taken && get().via.some((v) => v.frame === f) ? `Frame ${label(f)} has an intermediate shape already: move or remove it first.` : '';
  }
  // A local file's mesh of the neutral's topology, at the current frame.
  const viaInput = Object.assign(document.createElement('input'), { type: 'file', accept: '.obj,.fbx,.glb,.gltf,.usd,.usda,.usdc,.usdz', hidden: true, id: 'preroll-via-input' });
  document.body.append(viaInput);
  viaInput.addEventListener('change', async () => {
    const file = viaInput.files[0];
    viaInput.value = '';
    if (!file) return;
    const f = Math.round(store.get().frame);
    const problem = viaFrameProblem(store.get(), f);
    if (problem) return notice.error(problem);
    const r = view.loadIntermediate(new Uint8Array(await file.arrayBuffer()), file.name);
    if (!r.ok) return notice.error(`Intermediate shape ${file.name}: ${r.error}. The previous result stays.`);
    addVia({ source: 'file', name: file.name, frame: f });
    notice.info(`${file.name} is an intermediate shape at frame ${label(f)}. A link cannot carry this local file: whoever opens it is told to load it.`);
  });
  // … or fetched from a URL (the link carries it).
  async function viaFromUrl(typed) {
    const url = typed.trim();
    if (!url) return;
    const f = Math.round(store.get().frame);
    const problem = viaFrameProblem(store.get(), f);
    if (problem) return notice.error(problem);
    const fetched = await fetchTyped('Intermediate shape', url);
    if (!fetched) return;
    const r = view.loadIntermediate(fetched.bytes, fetched.name, url);
    if (!r.ok) return notice.error(`Intermediate shape ${url}: ${r.error}. The previous result stays.`);
    addVia({ source: 'url', url, frame: f });
    warnLongLink();
    notice.info(`${fetched.name} is an intermediate shape at frame ${label(f)} (by URL: in the link).`);
  }
  function remove() {
    const list = get().via;
    if (!(via.selected >= 0 && via.selected < list.length)) return;
    setPreroll({ via: list.filter((_, i) => i !== via.selected) });
    via.selected = -1;
  }
  tag(viaFolder.add(via, 'propose').name('Propose intermediate shape'), 'via.propose');
  tag(viaFolder.add(via, 'fromRig').name('Use this rig frame'), 'via.fromRig');
  tag(viaFolder.add(via, 'fromFile').name('Add intermediate from file…'), 'via.fromFile');
  tag(viaFolder.add(urls, 'via').name('add intermediate URL'), 'url.via').onFinishChange(viaFromUrl);
  let viaSelect = tag(viaFolder.add(via, 'selected', { '-': -1 }).name('selected'), 'via.selected');
  // via.frame is the timeline's label of the selected shape's frame index.
  const viaFrame = tag(viaFolder.add(via, 'frame', 1, 239, 1).name('frame of selected'), 'via.frame').onChange((shown) => {
    const list = get().via;
    const frame = shown - label(0);
    if (via.selected >= 0 && via.selected < list.length) setPreroll({ via: list.map((v, i) => (i === via.selected ? { ...v, frame } : v)) });
  });
  tag(viaFolder.add(via, 'remove').name('Remove selected'), 'via.remove');
  let viaOptions = '';
  viaSelect.onChange(() => update(store.get()));

  // ---- Pose Fix of the rig route ----------------------------------------------------------------
  const pose = { key: 0, joint: 'lhumerus', rx: 0, ry: 0, rz: 0, reset: () => writeFix([0, 0, 0]), resetAll: () => setPreroll({ fixes: [] }) };
  const poseFolder = folder.addFolder('Pose Fix (rig route)');
  const writeFix = (rotate) => setPreroll({ fixes: setFix(get().fixes, pose.key, pose.joint, rotate) });
  let keyCtl = tag(poseFolder.add(pose, 'key', [0]).name('key pose'), 'pose.key');
  let jointCtl = tag(poseFolder.add(pose, 'joint', [pose.joint]).name('joint (or click one)'), 'pose.joint');
  const rotCtls = ['rx', 'ry', 'rz'].map((k, i) => tag(poseFolder.add(pose, k, -180, 180, 1).name(`turn ${'XYZ'[i]} (°)`), `pose.${k}`)
    .onChange(() => writeFix([pose.rx, pose.ry, pose.rz])));
  tag(poseFolder.add(pose, 'reset').name('Reset this joint'), 'pose.reset');
  tag(poseFolder.add(pose, 'resetAll').name('Reset all fixes'), 'pose.resetAll');
  let poseOptions = '';
  const showFix = () => {
    const fix = get().fixes.find((f) => f.key === pose.key && f.joint === pose.joint);
    [pose.rx, pose.ry, pose.rz] = fix ? fix.rotate : [0, 0, 0];
    for (const c of rotCtls) c.updateDisplay();
  };

  // ---- downloads ---------------------------------------------------------------------------------
  const exports = {
    glb() {
      const r = view.exportGlb(store.get());
      if (!r.ok) return notice.error(`GLB export failed: ${r.error}`);
      download(r.bytes, r.name, 'model/gltf-binary');
    },
    obj() {
      const r = view.exportObj(store.get());
      if (!r.ok) return notice.error(`OBJ export failed: ${r.error}`);
      download(r.bytes, r.name, 'text/plain');
    },
    objSequence() {
      const r = view.exportObjSequence();
      if (!r.ok) return notice.error(`OBJ sequence export failed: ${r.error}`);
      download(r.bytes, r.name, 'application/zip');
    },
  };
  const exportFolder = folder.addFolder('Export');
  tag(exportFolder.add(exports, 'glb').name('Download GLB (all frames)'), 'export.glb');
  tag(exportFolder.add(exports, 'obj').name('Download OBJ (this frame)'), 'export.obj');
  tag(exportFolder.add(exports, 'objSequence').name('Download OBJ sequence (.zip)'), 'export.objSequence');

  let flagTitle = null; // the toolbar flag's own title (the walk view's)
  function update(s) {
    // The toolbar's flag: what is shown cannot be carried by a link (as for a dropped file).
    const flag = document.getElementById('local-flag');
    if (flag) {
      flagTitle ??= flag.title;
      const local = s.mode === 'preroll' ? localShapes(s.preroll, s.params) : [];
      flag.hidden = s.mode === 'preroll' ? !local.length : s.content.kind !== 'local';
      flag.title = local.length ? `A link cannot carry these local files (whoever opens it is told to load them): ${local.join(', ')}. Shapes by URL are in the link.` : flagTitle;
    }
    folder.show(s.mode === 'preroll');
    if (s.mode !== 'preroll') return;
    for (const w of SHAPES) if (s.preroll.urls[w]) urls[w] = s.preroll.urls[w]; // a link's
    for (const c of urlCtls) c.updateDisplay();
    alignFolder.show(s.params['preroll.align'] === 'manual');
    const a = s.preroll.align;
    [align.rx, align.ry, align.rz] = a.rotate;
    [align.tx, align.ty, align.tz] = a.translate;
    align.scale = a.scale;
    for (const c of alignCtls) c.updateDisplay();

    const list = s.preroll.via;
    if (via.selected >= list.length) via.selected = list.length - 1;
    const options = Object.fromEntries([['-', -1], ...list.map((v, i) => [`${i + 1}: ${viaLabel(v)} @ ${label(v.frame)}`, i])]);
    if (JSON.stringify(options) !== viaOptions) {
      viaOptions = JSON.stringify(options);
      viaSelect = tag(viaSelect.options(options).name('selected'), 'via.selected').onChange(() => update(store.get()));
    }
    via.selected = Math.min(via.selected, list.length - 1);
    if (list[via.selected]) via.frame = label(list[via.selected].frame);
    viaFrame.min(label(1)).max(label(Math.max(1, s.params['preroll.frames'] - 1)));
    viaSelect.updateDisplay();
    viaFrame.updateDisplay();

    const names = view.rigNames;
    const keys = view.rigKeyCount;
    poseFolder.show(s.params['preroll.method'] === 'rig');
    if (names && JSON.stringify([names, keys]) !== poseOptions) {
      poseOptions = JSON.stringify([names, keys]);
      if (!names.includes(pose.joint)) pose.joint = names[0];
      pose.key = Math.min(pose.key, keys - 1);
      keyCtl = keyCtl.options([...Array(keys).keys()]).name('key pose').onChange(showFix);
      jointCtl = jointCtl.options(names).name('joint (or click one)').onChange(showFix);
      tag(keyCtl, 'pose.key');
      tag(jointCtl, 'pose.joint');
    }
    keyCtl.updateDisplay();
    jointCtl.updateDisplay();
    showFix();
  }

  return {
    update,
    /** Selects a joint (name), a key pose or an intermediate shape (index) for editing. */
    select({ joint, key, via: v }) {
      if (joint !== undefined) pose.joint = joint;
      if (key !== undefined) pose.key = key;
      if (v !== undefined) via.selected = v;
      update(store.get());
    },
    get selection() {
      return { joint: pose.joint, key: pose.key, via: via.selected };
    },
  };
}
