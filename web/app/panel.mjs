// The parameter panel (lil-gui). Every parameter control is made from the registry in
// wasm/js/params.mjs; controls only write the state, update() shows it.
import GUI from 'lil-gui';
import { paramGroups } from '../../wasm/js/params.mjs';

/**
 * store: the app store; samples: names of the built-in samples;
 * actions: { openFile(), frameCharacter() } for the panel's buttons.
 * Returns { update(state), setClips(clips) }.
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

  const values = {};
  const controllers = [];
  for (const g of paramGroups()) {
    const folder = gui.addFolder(g.label);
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
    update(state) {
      content.sample = state.content.kind === 'sample' ? state.content.name : '';
      content.clip = state.clip;
      Object.assign(values, state.params);
      for (const c of [sampleCtl, clipCtl, ...controllers]) c.updateDisplay();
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
