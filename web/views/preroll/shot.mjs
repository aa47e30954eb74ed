// The shot after the pre-roll: its frames as shapes of the target's topology, shown on the
// timeline after the pre-roll, its first step the velocity the pre-roll meets. preroll.shot picks it:
//   'sample' the sample's own shot: the mannequin's walk (its first frame is the mannequin sample's
//            target); the tube is a generated pair with no motion to continue into, so it has none;
//   'none'   no shot: the pre-roll stops at the target;
//   'file'   a GLB/glTF with a skinned or morph-target animation (its first clip), or an OBJ sequence
//            (several files, one frame each, in natural name order), loaded in this page (a link only
//            names it: preroll.shotFile) or fetched from http(s) URLs (preroll.shotUrl: a GLB/glTF, or
//            an OBJ sequence's pattern name.%04d.obj of preroll.shotFrames frames; a link reopens it).
// No DOM here: the view and its tests call it with the core.
import { skinAssetMesh } from '../../../wasm/js/autorig.mjs';
import { shapeOfAsset } from '../../../wasm/js/preroll.mjs';
import { fetchBytes } from '../../app/content.mjs';
import { SHOT_PATTERN } from './preroll-state.mjs';
import { topologyDifference, urlName } from './shapes.mjs';

/** At most this many floats of shot frames are kept (frames × vertices × 3: 128 MB). */
export const MAX_SHOT_FLOATS = 32 * 1024 * 1024;

/** The shot loaded in this page: { name, url ('' for local files), fps (null: an OBJ sequence has none), frames, triangles } or null. */
export const loadedShot = { shot: null, version: 0 };
const failedUrls = new Map(); // shot URL → why it could not be fetched or read (a link's)

let walk = null; // the mannequin's walk, skinned once: a shot or the failure

function walkShot(core) {
  if (walk) return walk;
  const s = core.sample('walk');
  if (!s.ok) return (walk = { ok: false, error: `the walk sample failed: ${s.error}` });
  const clip = s.asset.info.clips[0];
  const r = skinnedFrames(core, s.asset, clip, 'the walk sample');
  const mesh = s.asset.mesh(0);
  s.asset.dispose();
  return (walk = r.ok ? { ok: true, shot: { name: 'walk (sample)', fps: clip.fps, frames: r.frames, triangles: mesh.indices } } : r);
}

function skinnedFrames(core, asset, clip, what) {
  const frames = [];
  for (let f = 0; f < clip.frames; f++) {
    const r = skinAssetMesh(core, asset, 0, 0, f);
    if (!r.ok) return { ok: false, error: `${what}: frame ${f}: ${r.error}` };
    frames.push(r.positions);
  }
  return { ok: true, frames };
}

/** base + Σ weights[t] · deltas[t] of each clip frame (mesh 0's morph-weight animation). */
function morphFrames(mesh, weights, clip) {
  const T = weights.targets;
  const frames = [];
  for (let f = 0; f < clip.frames; f++) {
    const p = Float32Array.from(mesh.positions);
    for (let t = 0; t < T; t++) {
      const w = weights.weights[f * T + t];
      if (w === 0) continue;
      const d = mesh.morphTargets[t].deltas;
      for (let i = 0; i < p.length; i++) p[i] += w * d[i];
    }
    frames.push(p);
  }
  return frames;
}

const tooLarge = (frames, vertices) => frames * vertices * 3 > MAX_SHOT_FLOATS;

/** One GLB/glTF file's first clip on its first mesh → { ok, shot } or { ok: false, error }. */
function animatedShot(core, bytes, name) {
  const r = core.loadAsset(bytes, name);
  if (!r.ok) return r;
  const asset = r.asset;
  try {
    const mesh = asset.mesh(0);
    if (!mesh) return { ok: false, error: `${name}: the file has no mesh` };
    const clip = asset.info.clips[0];
    if (!clip || clip.frames < 2) return { ok: false, error: `${name}: no animation of 2 frames or more (a shot needs its first step)` };
    if (tooLarge(clip.frames, mesh.positions.length / 3)) return { ok: false, error: `${name}: ${clip.frames} frames of ${mesh.positions.length / 3} vertices are too many to keep (at most ${MAX_SHOT_FLOATS / 3} vertex frames)` };
    const weights = clip.morphWeights.find((w) => w.mesh === 0);
    let frames;
    if (weights) frames = morphFrames(mesh, weights, clip);
    else if (mesh.skinJoints && mesh.inverseBind) {
      const s = skinnedFrames(core, asset, clip, name);
      if (!s.ok) return s;
      frames = s.frames;
    } else return { ok: false, error: `${name}: its first mesh is neither skinned nor morph-animated, so the animation does not move it` };
    return { ok: true, shot: { name, fps: clip.fps, frames, triangles: mesh.indices } };
  } finally {
    asset.dispose();
  }
}

/** OBJ files, one frame each, in natural name order (name.2.obj before name.10.obj) → { ok, shot } or an error. */
function objSequence(core, files) {
  const sorted = [...files].sort((a, b) => a.name.localeCompare(b.name, 'en', { numeric: true }));
  const frames = [];
  let triangles = null;
  for (const [i, f] of sorted.entries()) {
    const r = core.loadAsset(f.bytes, f.name);
    if (!r.ok) return r;
    const s = shapeOfAsset(r.asset, f.name);
    r.asset.dispose();
    if (!s.ok) return s;
    if (i === 0) {
      if (tooLarge(sorted.length, s.positions.length / 3)) return { ok: false, error: `${sorted.length} frames of ${s.positions.length / 3} vertices are too many to keep` };
      triangles = s.triangles;
    } else if (s.positions.length !== frames[0].length || s.triangles.length !== triangles.length || s.triangles.some((x, k) => x !== triangles[k]))
      return { ok: false, error: `${f.name} (frame ${i} of the sequence): ${s.positions.length / 3} vertices and ${s.triangles.length / 3} triangles, ${sorted[0].name} has ${frames[0].length / 3} and ${triangles.length / 3}: every frame of a sequence shares one topology` };
    frames.push(s.positions);
  }
  const name = `${sorted[0].name} … ${sorted.at(-1).name} (${sorted.length} files)`;
  return { ok: true, shot: { name, fps: null, frames, triangles } };
}

/**
 * The shot of local files, checked against `of` ({ neutral #V*3, triangles #F*3 }: the shown
 * shapes) → { ok, shot: { name, fps, frames: [#V*3 per frame], triangles } } or { ok: false, error }
 * (another topology, no animation, one OBJ alone). files: [{ bytes: Uint8Array, name }].
 * Kept as loadedShot only when it is good: a refused file loses nothing.
 */
export function loadShot(core, files, of, url = '') {
  if (!files.length) return { ok: false, error: 'no file picked' };
  const objs = files.filter((f) => /\.obj$/i.test(f.name));
  let r;
  if (files.length === 1 && objs.length === 0) r = animatedShot(core, files[0].bytes, files[0].name);
  else if (objs.length !== files.length) return { ok: false, error: 'several files make an OBJ sequence (one frame each, .obj only); a GLB/glTF shot is one file' };
  else if (files.length === 1) return { ok: false, error: `${files[0].name} is one frame: pick every file of the OBJ sequence (2 or more) at once` };
  else r = objSequence(core, files);
  if (!r.ok) return r;
  const problem = topologyProblem(r.shot, of);
  if (problem) return { ok: false, error: problem };
  r.shot.url = url;
  loadedShot.shot = r.shot;
  loadedShot.version++;
  return r;
}

/** Why a shot does not fit the shapes ({ neutral, triangles }), or '' when it has their topology. */
export function topologyProblem(shot, of) {
  const d = topologyDifference(shot.frames[0], shot.triangles, of);
  return d && `the shot ${shot.name} has ${d}, the pre-roll's shapes have ${of.neutral.length / 3} and ${of.triangles.length / 3}: a shot must share the target's topology`;
}

/** The key of the shot a state picks (equal keys, equal shots); shotUrl: state.preroll.shotUrl. */
export function shotKey(params, shotUrl = '') {
  const source = params['preroll.shot'];
  return JSON.stringify(source === 'sample' ? [source, params['preroll.shape']] : source === 'file' ? [source, loadedShot.version, shotUrl] : [source]);
}

/** The URLs of a shot URL: the URL itself (frames 0), or its pattern's frames 0 .. frames-1 (name.%04d.obj → name.0000.obj …). */
export function shotUrls(url, frames) {
  const m = url.match(SHOT_PATTERN);
  if (!m) return [url];
  const width = m[1] ? Number(m[1].slice(1)) : 0;
  return Array.from({ length: frames }, (_, i) => url.replace(SHOT_PATTERN, String(i).padStart(width, '0')));
}

/**
 * Fetches a shot URL (url, frames: as state.preroll.shotUrl, shotFrames; validated) and loads it as
 * the shot of `of` (as loadShot) → loadShot's answer, or { ok: false, error } naming the URL that failed
 * (nothing kept: the previous shot stays).
 */
export async function fetchShot(core, url, frames, of) {
  const list = shotUrls(url, frames);
  const fetched = await Promise.all(list.map((u) => fetchBytes(u)));
  const failed = fetched.find((f) => !f.ok);
  const r = failed ?? loadShot(core, fetched.map((f, i) => ({ bytes: f.bytes, name: urlName(list[i]) })), of, url);
  if (r.ok) failedUrls.delete(url);
  return r.ok || failed ? r : { ok: false, error: `${url}: ${r.error}` };
}

/** Fetches the shot state s gives by URL (a link's) when it is not the loaded one; a failure is remembered for shotOf. of: the state's shapes. */
export async function fetchLinkedShot(core, s, of) {
  const { shotUrl, shotFrames } = s.preroll;
  if (s.params['preroll.shot'] !== 'file' || !shotUrl || loadedShot.shot?.url === shotUrl) return;
  const r = await fetchShot(core, shotUrl, shotFrames, of);
  if (!r.ok) failedUrls.set(shotUrl, r.error);
}

/**
 * The shot of a state: params (preroll.shot, preroll.shape), shotFile (the name a link recorded),
 * shotUrl (state.preroll.shotUrl: then only the shot fetched from there)
 * → { ok, shot: null (none) | { name, url, fps, frames, triangles } } or { ok: false, error }.
 */
export function shotOf(core, params, shotFile, shotUrl = '') {
  const source = params['preroll.shot'];
  if (source === 'none') return { ok: true, shot: null };
  if (source === 'file' && shotUrl) {
    if (loadedShot.shot?.url === shotUrl) return { ok: true, shot: loadedShot.shot };
    return { ok: false, error: failedUrls.get(shotUrl) ?? `${shotUrl} is not loaded yet` };
  }
  if (source === 'file') {
    if (loadedShot.shot && !loadedShot.shot.url) return { ok: true, shot: loadedShot.shot };
    return { ok: false, error: shotFile ? `the shot was a local file (${shotFile}): a link cannot carry files, load it again (Shot: Load shot…)` : 'load a shot first (Shot: Load shot…)' };
  }
  return params['preroll.shape'] === 'mannequin' ? walkShot(core) : { ok: true, shot: null };
}

/**
 * The timeline index that shows the same frame after the pre-roll's N changes from `from` to `to`
 * before a shot: a shot frame (index ≥ from, label ≥ 0: the target is the shot's frame 0) keeps its
 * label; a pre-roll frame keeps its index, at most the new target's.
 */
export const keptFrame = (frame, from, to) => (frame >= from ? frame + to - from : Math.min(frame, to));

/**
 * The velocity match a state asks of a shot: params (preroll.frames, hold, match, matchFrames), via
 * (state.preroll.via) → null (no shot) or { on, frames, next, why }: the window is
 * preroll.matchFrames, shortened to the frames after the last key before the target (the hold or an
 * intermediate shape) as the core does; under 2 frames, or switched off, there is none (why says so).
 */
export function velocityMatch(params, via, shot) {
  if (!shot) return null;
  const n = params['preroll.frames'];
  const lastKey = Math.max(params['preroll.hold'], ...via.map((v) => v.frame).filter((f) => f < n));
  const frames = Math.min(params['preroll.matchFrames'], n - lastKey);
  const why = !params['preroll.match'] ? 'switched off' : frames < 2 ? `only ${n - lastKey} frame between the last key (frame ${lastKey}) and the target` : '';
  return { on: !why, frames: why ? 0 : frames, next: shot.frames[1], why };
}
