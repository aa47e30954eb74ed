// The shot's controls and readout in the pre-roll view: 'Load shot…' in a 'Shot' folder of the panel
// (one GLB/glTF with an animation, or every file of an OBJ sequence at once; shot.mjs reads them), a
// shot URL (a GLB/glTF, or an OBJ sequence's pattern name.%04d.obj with its frame count; the link
// carries it) and a line under the legend's readout: what the shot is, and the velocity match's
// last-step mismatch (data-mismatch holds the number, as the CLI's report's velocityMatch.lastStepMismatch).
import './preroll.css';
import { MAX_SHOT_URL_FRAMES, shotUrlProblem } from './preroll-state.mjs';

/** A fraction as a percentage for the readout ('–' when unknown). */
const percent = (x) => (Number.isFinite(x) ? `${(100 * x).toFixed(1)}%` : '–');

/**
 * gui: the panel's lil-gui; store: the app store; view: the pre-roll view (loadShot, fetchShot); notice: the
 * page's notice; legend: the legend's element (the readout line goes in it).
 * Returns { update(state), readout(numbers) }.
 */
export function createShotControls(gui, store, view, notice, legend) {
  const folder = gui.addFolder('Shot');
  folder.domElement.id = 'preroll-shot-controls';
  const input = Object.assign(document.createElement('input'), { type: 'file', accept: '.glb,.gltf,.fbx,.obj,.usd,.usda,.usdc,.usdz', multiple: true, hidden: true, id: 'preroll-shot-input' });
  document.body.append(input);
  input.addEventListener('change', async () => {
    const files = await Promise.all([...input.files].map(async (f) => ({ name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) })));
    input.value = '';
    if (!files.length) return;
    took(view.loadShot(files), { shotFile: '', shotUrl: '', shotFrames: 0 }, 'A link cannot carry this local file: whoever opens it is told to load it.');
  });
  /** A shot loaded (r: loadShot's answer) becomes the state's (where: its preroll fields; the name a local file's). */
  function took(r, where, linkable) {
    if (!r.ok) return notice.error(`Shot: ${r.error}. The previous shot stays.`);
    notice.info(`${r.shot.name} is the shot: ${r.shot.frames.length} frames${r.shot.fps ? ` at ${+r.shot.fps.toFixed(3)} fps` : ''}, its first frame the target. ${linkable}`);
    const s = store.get();
    const next = { ...s.preroll, ...where, shotFile: where.shotUrl ? '' : r.shot.name };
    // Loaded again from the same place the state would not change, and so not rebuild: step off the file first.
    if (s.params['preroll.shot'] === 'file' && ['shotFile', 'shotUrl', 'shotFrames'].every((k) => s.preroll[k] === next[k])) store.set({ params: { 'preroll.shot': 'none' } }, 'loaded');
    store.set({ params: { 'preroll.shot': 'file' }, preroll: next });
  }
  const load = folder.add({ load: () => input.click() }, 'load').name('Load shot… (GLB or OBJ sequence)');
  load.domElement.dataset.edit = 'shot.load';
  // By URL: frames 0 for one GLB/glTF, the count of a name.%04d.obj pattern's frames 0 .. count-1.
  const typed = { url: '', frames: 0 };
  const urlCtl = folder.add(typed, 'url').name('shot URL (GLB or name.%04d.obj)').onFinishChange(async (value) => {
    const url = value.trim();
    if (!url) return;
    const problem = shotUrlProblem(url, typed.frames);
    if (problem) return notice.error(`Shot URL: ${problem}. The previous shot stays.`);
    took(await view.fetchShot(url, typed.frames), { shotUrl: url, shotFrames: typed.frames }, 'By URL: the link carries it.');
  });
  urlCtl.domElement.dataset.edit = 'shot.url';
  const framesCtl = folder.add(typed, 'frames', 0, MAX_SHOT_URL_FRAMES, 1).name('frames of a %04d URL');
  framesCtl.domElement.dataset.edit = 'shot.frames';

  const line = document.createElement('div');
  line.id = 'preroll-shot';
  line.hidden = true;
  legend.append(line);

  return {
    update(s) {
      folder.show(s.mode === 'preroll');
      if (s.preroll.shotUrl) Object.assign(typed, { url: s.preroll.shotUrl, frames: s.preroll.shotFrames }); // a link's
      urlCtl.updateDisplay();
      framesCtl.updateDisplay();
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
