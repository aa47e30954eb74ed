// The crowd folder of the parameter panel (lil-gui): the layout in state.crowd, shown in crowd mode.
import { CROWD_RANGES } from './crowd-state.mjs';

const CONTROLS = [
  ['count', 'agents', 1],
  ['spacing', 'spacing (m)', 0.05],
  ['jitter', 'position jitter (× spacing)', 0.01],
  ['headingJitter', 'heading jitter (±°)', 1],
  ['offsetMax', 'start offset max (frames)', 1],
  ['seed', 'seed', 1],
];
const SEED_SLIDER_MAX = 9999; // the slider's range; a link may hold any seed up to 2^31 - 1

/** gui: the panel's lil-gui; actions: { run(), downloadAgents() }. Returns { update(state) }. */
export function createCrowdPanel(gui, store, actions) {
  const folder = gui.addFolder('Crowd');
  const values = { run: actions.run, downloadAgents: actions.downloadAgents };
  const ctls = CONTROLS.map(([key, name, step]) => {
    const r = CROWD_RANGES[key];
    values[key] = r.min;
    const c = folder.add(values, key, r.min, key === 'seed' ? SEED_SLIDER_MAX : r.max, step).name(name);
    c.domElement.dataset.crowd = key;
    c.onChange((v) => store.set({ crowd: { ...store.get().crowd, [key]: v } }));
    return c;
  });
  folder.add(values, 'run').name('Adapt again');
  folder.add(values, 'downloadAgents').name('Download AGENTS.json').domElement.dataset.crowd = 'download-agents';
  folder.hide();
  let shownMode = null;
  return {
    update(state) {
      if (shownMode !== state.mode) {
        shownMode = state.mode;
        folder.show(state.mode === 'crowd').open(state.mode === 'crowd');
      }
      Object.assign(values, state.crowd);
      for (const c of ctls) c.updateDisplay();
    },
  };
}
