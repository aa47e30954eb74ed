// The page's crowd mode: up to 1,000 copies of the shown clip spread by a seeded layout
// (state.crowd), each adapted onto the walk view's ground (state.terrain) in a pool of Web Workers,
// drawn as GPU-skinned characters with level of detail (draw.mjs). A run shows its progress and can
// be cancelled; the agents done so far stay. A ground edit re-adapts only the agents whose paths
// cross the change (ground-change.mjs), the newest edit cancelling a run still going. A failed plan
// (bad ground, no clip) keeps the previous crowd.
import * as THREE from 'three';
import { placeClip } from '../../../wasm/js/crowd/place.mjs';
import { placePreset } from '../../../wasm/js/terrain.mjs';
import { download } from '../preroll/controls.mjs';
import { GroundView } from '../walk/terrain.mjs';
import { presetOf } from '../walk/terrain-state.mjs';
import { agentsJson, clipPathOf } from './agents-file.mjs';
import { validateCrowd } from './crowd-state.mjs';
import { CrowdDrawing, NEAR_AGENTS } from './draw.mjs';
import { CrowdGhost } from './ghost.mjs';
import { DISPLAY_SAMPLES, crowdGround } from './ground.mjs';
import { boundsOf, crowdBounds, layoutCrowd } from './layout.mjs';
import { createCrowdPanel } from './panel.mjs';
import { runPool } from './pool.mjs';
import { packMatrices } from './pose-pack.mjs';
import { createProgress } from './progress.mjs';
import { groundChange, strokesChanged } from './ground-change.mjs';

const WALK_MARGIN = 1; // metres of ground around each agent's root path
const RUN_DELAY_MS = 400; // a slider drag starts one run, when it rests
const ARRIVAL_REDRAW_MS = 1000;
const PATH_MARGIN = 0.3; // m around an agent's joints on a frame: the ground its adaptation reads
const FOV = 40; // as the walk view's camera
const VIEW_DIRECTION = new THREE.Vector3(0.6, 0.8, 1).normalize();
const INPUTS = ['crowd', 'terrain', 'params', 'clip', 'content'];

const terrainParamsOf = (s) => Object.fromEntries(Object.entries(s.params).filter(([k]) => k.startsWith('terrain.')));

/**
 * core, view (the Viewer, app/viewer.mjs), store, notice: the page's; gui: the panel's lil-gui; overlay: the
 * element the progress bar goes in; source(): { character, content, meshGround } of the walk view.
 * Returns { sync(state, changed), show(), setVisible(bool), cameraFraming(), numbers, joint(i, f, j) }.
 */
export function createCrowdMode({ core, view, store, notice, gui, overlay, source }) {
  const groundView = new GroundView(view.scene);
  const progress = createProgress(overlay, { cancel: () => stop('cancelled'), resume: () => launch() });
  const panel = createCrowdPanel(gui, store, { run: () => start(store.get(), true), downloadAgents });
  let plan = null; // { key, agents, bounds, setup, skeleton, clipPath, clip } of the crowd shown
  let drawing = null;
  let ghost = null; // CrowdGhost of the plan: the input clip over the near agents
  let run = null; // { total, todo, done, failed, status, seconds, workSeconds (the agents' adapt time summed), workers, pool, firstError }
  let failedKey = '';
  let timer = null;
  let visible = false;
  let counts = { near: 0, far: 0 };
  let sinks = []; // each adapted agent's worst penetration (m), from its adapt report
  let poseMs = 0; // the last drawing.update: what 1,000 agents cost the page per frame
  let redrawQueued = false;
  const ids = new WeakMap(); // a number per shown character: a new content is a new crowd
  let nextId = 1;
  const characterId = (c) => {
    if (!c) return 0;
    if (!ids.has(c)) ids.set(c, nextId++);
    return ids.get(c);
  };
  const keyOf = (s) => JSON.stringify([characterId(source().character), s.clip, { ...s.terrain, brush: 0, show: 0 }, terrainParamsOf(s), s.crowd]);
  const layoutKeyOf = (s) => JSON.stringify([characterId(source().character), s.clip, s.crowd]); // the same agents

  /** The layout, grounds and worker setup for a state → { ok, plan } or { ok: false, error }. */
  function makePlan(s, key) {
    const { character, content, meshGround } = source();
    const clip = character?.info.clips[s.clip];
    if (!clip || clip.frames < 2) return { ok: false, error: 'the shown content has no clip to walk' };
    const asset = character.asset;
    const placed = placePreset(core, asset, presetOf(s.terrain), { clip: s.clip, ahead: s.terrain.ahead, params: terrainParamsOf(s) });
    if (!placed.ok) return placed;
    // The clip's start and heading as the core's placement reads them (placed where it is).
    const at = placeClip(core, asset, { clip: s.clip });
    if (!at.ok) return at;
    at.asset.dispose();
    const walk = { start: [at.report.startInput[0], at.report.startInput[2]], heading: at.report.headingInput };
    const p = asset.modelPositions(s.clip), J = character.info.parents.length;
    const roots = [];
    for (let i = 0; i < p.length; i += J * 3) roots.push([p[i], p[i + 2]]);
    const agents = layoutCrowd(s.crowd, walk);
    const bounds = crowdBounds(agents, walk, boundsOf(roots, WALK_MARGIN));
    const ground = crowdGround(core, s.terrain, placed.preset, bounds, meshGround, DISPLAY_SAMPLES);
    if (!ground.ok) return ground;
    // The workers make the clip again: a sample by name, anything else from its GLB (that clip only).
    let sourceMessage, sourceClip = s.clip;
    if (content?.kind === 'sample') sourceMessage = { sample: content.name };
    else {
      const e = asset.export('glb', s.clip);
      if (!e.ok) {
        if (!ground.shared) ground.ground.dispose();
        return e;
      }
      sourceMessage = { bytes: e.bytes, name: 'crowd-clip.glb' };
      sourceClip = 0;
    }
    const setup = {
      type: 'setup', source: sourceMessage, clip: sourceClip, terrain: s.terrain, params: terrainParamsOf(s), placed: placed.preset,
      bounds, mesh: s.terrain.kind === 'mesh' ? meshGround.mesh() : null,
    };
    const rest = new Float32Array(J * 8);
    packMatrices(asset.modelMatrices(s.clip, 0), rest, 0);
    const meshes = character.info.meshes.map((_, i) => asset.mesh(i)).filter((m) => m.skinJoints && m.skinWeights && m.inverseBind);
    const skeleton = { parents: character.info.parents, names: character.info.jointNames, frames: clip.frames, figureHeight: character.info.figureHeight, rest, meshes };
    const terrain = { ...s.terrain, brush: 0, show: 0 };
    return { ok: true, plan: { key, layoutKey: layoutKeyOf(s), terrain, params: terrainParamsOf(s), agents, bounds, setup, skeleton, clipPath: clipPathOf(content), clip: s.clip, walk, input: p, ground, stale: new Set() } };
  }

  function redraw() {
    if (!drawing || !visible) return;
    const s = store.get();
    const t0 = performance.now();
    counts = drawing.update(view.camera, s.frame, s.loop);
    ghost.update(drawing.near, plan.agents, s.frame, s.loop, s.params['view.ghost'] ? s.params['view.ghostOpacity'] : 0);
    poseMs = performance.now() - t0;
    view.needsRender = true;
  }
  const queueRedraw = () => {
    if (redrawQueued) return;
    redrawQueued = true;
    requestAnimationFrame(() => {
      redrawQueued = false;
      redraw();
    });
  };
  // Agents arriving redraw the crowd at most this often: a software GPU draws on the workers' cores.
  let lastArrival = 0, arrivalTimer = null;
  const arrivalRedraw = () => {
    if (arrivalTimer) return;
    arrivalTimer = setTimeout(() => {
      arrivalTimer = null;
      lastArrival = performance.now();
      queueRedraw();
    }, Math.max(0, lastArrival + ARRIVAL_REDRAW_MS - performance.now()));
  };
  view.controls.addEventListener('change', queueRedraw); // the level of detail follows the camera

  /** The shown crowd as AGENTS.json, for `rigless adapt --agents` (agents-file.mjs). */
  function downloadAgents() {
    if (!plan) return notice.error('Crowd: there is no crowd to download yet.');
    download(new TextEncoder().encode(agentsJson(plan.agents, plan.clipPath)), 'AGENTS.json', 'application/json');
    notice.info(`Crowd: AGENTS.json has ${plan.agents.length} agents on ${plan.clipPath}; headless: rigless adapt --agents AGENTS.json ` +
      `--terrain GROUND --out DIR${plan.clip ? ` --clip ${plan.clip}` : ''}.`);
  }

  /** Stops a running pool; status 'cancelled' (the user's) or 'paused' (left the mode: resumes on return). */
  function stop(status) {
    if (run?.status !== 'running') return;
    run.pool.cancel();
    run.status = status;
    run.seconds = (performance.now() - run.t0) / 1000;
    progress.update(run);
    redraw();
  }

  /**
   * The agents of `previous` whose adapted pose the edit to `next` (same agents) makes stale: those
   * whose joints on some frame (their xz bounds, padded) cross where the ground changed; all of them
   * when the adapt parameters or tags changed.
   */
  function staleAfter(previous, next) {
    const stale = new Set(previous.stale); // not adapted again since an earlier edit
    const rest = (t) => JSON.stringify({ ...t, strokes: 0, tags: 0 });
    const strokes = strokesChanged(previous.terrain.strokes, next.terrain.strokes);
    let change = null;
    if (JSON.stringify([previous.params, previous.terrain.tags]) === JSON.stringify([next.params, next.terrain.tags])) {
      if (!previous.ground.shared && !next.ground.shared) change = groundChange(previous.ground.ground, next.ground.ground, next.bounds, strokes);
      else if (rest(previous.terrain) === rest(next.terrain)) change = groundChange(null, null, next.bounds, strokes);
    }
    for (let i = 0; i < next.agents.length; ++i) if (drawing.has(i) && (!change || drawing.pathCrosses(i, change.crosses, PATH_MARGIN))) stale.add(i);
    next.changedCells = change ? change.cells : null;
    return stale;
  }

  /** Starts the pool on the agents not yet adapted, and those an edit made stale. */
  function launch() {
    if (!plan || run?.status === 'running') return;
    const todo = plan.agents.map((_, i) => i).filter((i) => !drawing.has(i) || plan.stale.has(i));
    const total = plan.agents.length;
    const r = { total, todo: todo.length, done: total - todo.length, failed: 0, status: 'running', seconds: 0, workSeconds: 0, t0: performance.now(), workers: 0, firstError: '' };
    r.pool = runPool({
      setup: plan.setup, agents: plan.agents, todo,
      onResult(m) {
        const agent = plan.agents[m.index];
        const frames = m.pose?.length / (plan.skeleton.parents.length * 8);
        if (m.type === 'agent' && frames === plan.skeleton.frames) {
          drawing.setAgent(m.index, m.pose, agent.offset);
          plan.stale.delete(m.index);
          r.workSeconds += m.ms / 1000;
          r.done++;
          sinks[m.index] = m.metrics.maxSink;
        } else {
          r.failed++;
          r.firstError ||= m.error ?? `agent ${m.index}: the adapted clip has ${frames} frames, not ${plan.skeleton.frames}`;
        }
        r.seconds = (performance.now() - r.t0) / 1000;
        progress.update(r);
        arrivalRedraw();
      },
    });
    r.workers = r.pool.size;
    run = r;
    progress.update(r);
    r.pool.done.then((end) => {
      if (run !== r || r.status !== 'running') return; // stopped, or replaced by a newer run
      r.seconds = (performance.now() - r.t0) / 1000;
      r.status = end.cancelled ? 'cancelled' : end.error || r.failed ? 'failed' : 'done';
      if (end.error) notice.error(`Crowd: ${end.error}. The agents done so far stay.`);
      if (r.failed) notice.error(`Crowd: ${r.failed} of ${r.total} agents could not be adapted (${r.firstError}).`);
      progress.update(r);
      redraw(); // the last agents are drawn when the run says it is done
    });
  }

  /** Plans the state's crowd (if its inputs changed, or `again`) and runs it. */
  function start(s, again = false) {
    clearTimeout(timer);
    timer = null;
    const checked = validateCrowd(s.crowd);
    if (checked.problems.length) {
      notice.error(`Crowd: ${checked.problems.join('; ')}.`);
      store.set({ crowd: checked.crowd }, 'loaded'); // comes back here with the valid values
      return;
    }
    const key = keyOf(s);
    if (!again && (key === failedKey || (plan?.key === key && run && run.status !== 'paused'))) return;
    stop('cancelled');
    if (again || plan?.key !== key) {
      const r = makePlan(s, key);
      if (!r.ok) {
        failedKey = key;
        notice.error(`Crowd: ${r.error}.${plan ? ' The previous crowd stays.' : ''}`);
        return;
      }
      failedKey = '';
      const previous = plan;
      plan = r.plan;
      groundView.set(plan.ground.ground); // a copy of its triangles
      // The same agents on an edited ground: they stay drawn, and only those the edit touches are
      // adapted again, each replaced when its new pose arrives.
      if (!again && previous && drawing && previous.layoutKey === plan.layoutKey) plan.stale = staleAfter(previous, plan);
      else {
        drawing?.dispose();
        ghost?.dispose();
        drawing = new CrowdDrawing(view.scene, view.renderer, plan.skeleton, plan.agents.length);
        ghost = new CrowdGhost(view.scene, plan.skeleton.parents, plan.input, plan.walk, NEAR_AGENTS);
        sinks = new Array(plan.agents.length).fill(null);
        setVisible(visible);
      }
      // The previous core ground was kept to compare with; a shared one is the walk view's loaded ground.
      if (previous && !previous.ground.shared) previous.ground.ground.dispose();
    }
    launch();
  }

  function setVisible(v) {
    visible = v;
    if (drawing) drawing.visible = v;
    if (ghost && !v) ghost.lines.visible = false;
    if (groundView.mesh) groundView.mesh.visible = v;
    progress.setVisible(v);
    progress.update(run);
    if (v) redraw();
  }

  return {
    /** Follows the state: entering crowd mode runs at once, changed inputs after a pause; leaving pauses. */
    sync(s, changed) {
      if (changed.has('crowd') || changed.has('mode')) panel.update(s);
      if (s.mode !== 'crowd') {
        if (changed.has('mode')) {
          clearTimeout(timer);
          stop('paused');
          setVisible(false);
        }
        return;
      }
      if (changed.has('mode')) {
        setVisible(true);
        start(s);
      } else if (INPUTS.some((k) => changed.has(k))) {
        if (changed.has('params')) queueRedraw(); // the ghost's
        clearTimeout(timer);
        timer = setTimeout(() => start(store.get()), RUN_DELAY_MS);
      }
    },
    /** Poses the crowd at the state's frame. */
    show: redraw,
    setVisible,
    /** A camera that sees the whole crowd, or null before the first plan. */
    cameraFraming() {
      if (!plan) return null;
      const { x0, x1, z0, z1 } = plan.bounds;
      const h = plan.skeleton.figureHeight || 1.75;
      const center = new THREE.Vector3((x0 + x1) / 2, h / 2, (z0 + z1) / 2);
      const radius = Math.hypot(x1 - x0, z1 - z0, h) / 2;
      const distance = (radius / Math.sin(THREE.MathUtils.degToRad(FOV / 2))) * 0.9;
      return { target: center.toArray(), position: center.clone().addScaledVector(VIEW_DIRECTION, distance).toArray() };
    },
    /** The run in numbers, for the browser tests. */
    get numbers() {
      if (!plan) return null;
      const { total, todo, done, failed, status, seconds, workSeconds, workers } = run ?? {};
      return { total, todo, done, failed, status, seconds, workSeconds, workers, stale: plan.stale.size, changedCells: plan.changedCells ?? null, sinks, agents: plan.agents, instances: counts, poseMs, drawCalls: drawing.drawCalls, drawn: drawing.agentCount, groundVertices: groundView.vertexCount, ghosts: ghost.shown };
    },
    /** World joint j of agent i at clip frame f (no offset), or null: for the browser tests. */
    joint: (i, f, j) => drawing?.joint(i, f, j) ?? null,
  };
}
