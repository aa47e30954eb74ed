// The shot's controls and readout in the pre-roll view: 'Load shot…' in a 'Shot' folder of the panel
// (one GLB/glTF with an animation, or every file of an OBJ sequence at once; shot.mjs reads them) and a
// line under the legend's readout: what the shot is, and the velocity match's last-step mismatch
// (data-mismatch holds the number, as the CLI's report's velocityMatch.lastStepMismatch).
import './preroll.css';

/** A fraction as a percentage for the readout ('–' when unknown). */
const percent = (x) => (Number.isFinite(x) ? `${(100 * x).toFixed(1)}%` : '–');

/**
 * gui: the panel's lil-gui; store: the app store; view: the pre-roll view (loadShot); notice: the
 * page's notice; legend: the legend's element (the readout line goes in it).
 * Returns { update(state), readout(numbers) }.
 */
export function createShotControls(gui, store, view, notice, legend) {
  const folder = gui.addFolder('Shot');
  folder.domElement.id = 'preroll-shot-controls';
  const input = Object.assign(document.createElement('input'), { type: 'file', accept: '.glb,.gltf,.obj', multiple: true, hidden: true, id: 'preroll-shot-input' });
  document.body.append(input);
  input.addEventListener('change', async () => {
    const files = await Promise.all([...input.files].map(async (f) => ({ name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) })));
    input.value = '';
    if (!files.length) return;
    const r = view.loadShot(files);
    if (!r.ok) return notice.error(`Shot: ${r.error}. The previous shot stays.`);
    notice.info(`${r.shot.name} is the shot: ${r.shot.frames.length} frames${r.shot.fps ? ` at ${+r.shot.fps.toFixed(3)} fps` : ''}, its first frame the target. A link cannot carry this local file: whoever opens it is told to load it.`);
    const s = store.get();
    // Loaded again under the same name the state would not change, and so not rebuild: step off the file first.
    if (s.params['preroll.shot'] === 'file' && s.preroll.shotFile === r.shot.name) store.set({ params: { 'preroll.shot': 'none' } }, 'loaded');
    store.set({ params: { 'preroll.shot': 'file' }, preroll: { ...store.get().preroll, shotFile: r.shot.name } });
  });
  const load = folder.add({ load: () => input.click() }, 'load').name('Load shot… (GLB or OBJ sequence)');
  load.domElement.dataset.edit = 'shot.load';

  const line = document.createElement('div');
  line.id = 'preroll-shot';
  line.hidden = true;
  legend.append(line);

  return {
    update(s) {
      folder.show(s.mode === 'preroll');
      // The toolbar's flag (also set by the pre-roll edits): a local shot file cannot be carried by a link.
      const flag = document.getElementById('local-flag');
      if (flag && s.mode === 'preroll' && s.params['preroll.shot'] === 'file') flag.hidden = false;
    },
    /** numbers: the view's numbers (shot: { name, frames, fps, match, matchFrames, why, lastStepMismatch } or null). */
    readout(numbers) {
      const shot = numbers?.shot;
      line.hidden = !shot;
      if (!shot) {
        for (const k of ['mismatch', 'match', 'matchFrames']) delete line.dataset[k];
        return;
      }
      Object.assign(line.dataset, { mismatch: String(shot.lastStepMismatch), match: String(shot.match), matchFrames: String(shot.matchFrames) });
      const where = numbers.label >= 0 ? `shot frame ${numbers.label}` : `pre-roll frame ${numbers.label}`;
      const match = shot.match ? `velocity matched over ${shot.matchFrames} frames` : `no velocity match (${shot.why})`;
      line.textContent = `${where} · shot ${shot.name}: ${shot.frames} frames at ${+shot.fps.toFixed(3)} fps · ${match}: last step off the shot's by ${percent(shot.lastStepMismatch)}`;
      line.title = "Largest per-vertex difference between the pre-roll's last step and the shot's first step, over the shot's largest step (rigless preroll --shot reports the same)";
    },
  };
}
