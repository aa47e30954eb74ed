// The parameter panel (lil-gui). Every parameter control is made from the registry in
// wasm/js/params.mjs; controls only write the state, update() shows it.
import GUI from 'lil-gui';
import { paramGroups } from '../../wasm/js/params.mjs';
import { BRUSH_MODES, TERRAIN_KINDS } from '../views/walk/terrain-state.mjs';
import { MODES } from './state.mjs';

/**
 * store: the app store; samples: names of the built-in samples;
 * actions: { openFile(), frameCharacter(), loadGround(), clearStrokes(), clearTags() } for the panel's buttons.
 * Returns { update(state), setClips(clips), gui } (gui: for views that add their own folders).
 */
export function createPanel(store, samples, actions) {
  const gui = new GUI({ title: 'Rigless' });
  gui.domElement.id = 'panel';

  // Proxy objects that lil-gui binds to; they mirror the state and are refreshed by update().
  const content = { sample: '', clip: 0, openFile: actions.openFile, frameCharacter: actions.frameCharacter };
  const contentFolder = gui.addFolder('Content');
  const sampleCtl = contentFolder.add(content, 'sample', ['', ...samples]).name('sample');
  sampleCtl.domElement.dataset.control = 'sample';
  sampleCtl.onChange((name) => name && store.set({ content: { kind: 'sample', name } }));
  let clipCtl = contentFolder.add(content, 'clip', { '-': 0 }).name('clip');
  contentFolder.add(content, 'openFile').name('Open file…');
  contentFolder.add(content, 'frameCharacter').name('Frame character');
  // The view mode (state.mode); a new mode starts at its first frame with the camera framed on it.
  content.mode = 'walk';
  const modeCtl = gui.add(content, 'mode', MODES).name('view');
  modeCtl.domElement.dataset.control = 'mode';
  modeCtl.onChange((mode) => store.set({ mode, frame: 0, camera: null, playing: true }));
  const folders = {};
  let shownMode = null; // the mode the folders were last shown for

  // The walk view's terrain (state.terrain): ground, brush, before/after.
  const terrain = { kind: '', riser: 0, tread: 0, count: 0, slopeDegrees: 0, amplitude: 0, wavelength: 0, ahead: 0, mode: 'off', radius: 0, strength: 0, adapted: true,
    loadGround: actions.loadGround, clearStrokes: actions.clearStrokes, clearTags: actions.clearTags };
  const terrainFolder = gui.addFolder('Terrain');
  const setTerrain = (patch) => store.set({ terrain: { ...store.get().terrain, ...patch } });
  const brushSet = (patch) => setTerrain({ brush: { ...store.get().terrain.brush, ...patch } });
  const terrainCtls = [
    terrainFolder.add(terrain, 'adapted').name('adapted (off: original)').onChange((v) => setTerrain({ show: v ? 'adapted' : 'original' })),
    terrainFolder.add(terrain, 'kind', TERRAIN_KINDS).name('ground').onChange((kind) => setTerrain({ kind })),
    terrainFolder.add(terrain, 'riser', 0.01, 0.5, 0.01).name('stair riser (m)').onChange((riser) => setTerrain({ riser })),
    terrainFolder.add(terrain, 'tread', 0.1, 2, 0.01).name('stair tread (m)').onChange((tread) => setTerrain({ tread })),
    terrainFolder.add(terrain, 'count', 1, 40, 1).name('stair count').onChange((count) => setTerrain({ count })),
    terrainFolder.add(terrain, 'slopeDegrees', -30, 30, 0.5).name('slope (°)').onChange((slopeDegrees) => setTerrain({ slopeDegrees })),
    terrainFolder.add(terrain, 'amplitude', 0, 0.5, 0.005).name('bump amplitude (m)').onChange((amplitude) => setTerrain({ amplitude })),
    terrainFolder.add(terrain, 'wavelength', 0.2, 10, 0.1).name('bump wavelength (m)').onChange((wavelength) => setTerrain({ wavelength })),
    terrainFolder.add(terrain, 'ahead', -5, 10, 0.1).name('feature ahead (m)').onChange((ahead) => setTerrain({ ahead })),
    terrainFolder.add(terrain, 'mode', BRUSH_MODES).name('brush').onChange((mode) => brushSet({ mode })),
    terrainFolder.add(terrain, 'radius', 0.05, 3, 0.05).name('brush radius (m)').onChange((radius) => brushSet({ radius })),
    terrainFolder.add(terrain, 'strength', 0.005, 1, 0.005).name('brush strength (m; smooth/flatten: fraction)').onChange((strength) => brushSet({ strength })),
  ];
  for (const c of terrainCtls) c.domElement.dataset.terrain = c.property;
  terrainFolder.add(terrain, 'loadGround').name('Load ground…');
  terrainFolder.add(terrain, 'clearStrokes').name('Clear brush strokes');
  terrainFolder.add(terrain, 'clearTags').name('Clear contact tags');

  const values = {};
  const controllers = [];
  for (const g of paramGroups()) {
    const folder = gui.addFolder(g.label);
    folders[g.group] = folder;
    if (g.group !== 'view') folder.close(); // the jobs' groups open on demand
    for (const def of g.params) {
      values[def.key] = def.default;
      let c;
      if (def.type === 'number') c = folder.add(values, def.key, def.min, def.max, def.step);
      else if (def.type === 'string') c = folder.add(values, def.key, def.options);
      else c = folder.add(values, def.key);
      c.name(def.unit ? `${def.name} (${def.unit})` : def.name);
      c.domElement.title = def.help;
      c.domElement.dataset.param = def.key;
      c.onChange((v) => store.set({ params: { [def.key]: v } }));
      controllers.push(c);
    }
  }

  return {
    gui,
    update(state) {
      content.sample = state.content.kind === 'sample' ? state.content.name : '';
      content.clip = state.clip;
      if (shownMode !== state.mode) {
        shownMode = content.mode = state.mode;
        modeCtl.updateDisplay();
        folders.preroll?.show(state.mode === 'preroll').open(state.mode === 'preroll');
        for (const f of [terrainFolder, folders.terrain]) f?.show(state.mode !== 'preroll');
      }
      Object.assign(values, state.params);
      const t = state.terrain;
      Object.assign(terrain, { ...t, ...t.brush, adapted: t.show === 'adapted' });
      for (const c of [sampleCtl, clipCtl, ...controllers, ...terrainCtls]) c.updateDisplay();
    },
    /** clips: the shown content's clip infos; the dropdown writes state.clip (an index). */
    setClips(clips) {
      const options = clips.length ? Object.fromEntries(clips.map((c, i) => [`${i}: ${c.name || 'clip'} (${c.frames} f)`, i])) : { '-': 0 };
      clipCtl = clipCtl.options(options).name('clip');
      clipCtl.onChange((i) => store.set({ clip: i, frame: 0 }));
      clipCtl.enable(clips.length > 1);
      clipCtl.updateDisplay();
    },
  };
}
