// The one serialisable app state: schema, defaults, validation, and the share-link codec.
// A link's hash is untrusted input: decoding never throws, it returns a usable state plus the
// problems it found (shown to the user as a notice).
//
// State (version 1):
//   content  { kind: 'sample', name } | { kind: 'url', url } | { kind: 'local', name }
//            'local' is a dropped file: a link cannot carry it, it is recorded only to say so.
//   clip     index into the content's clips
//   frame    displayed frame (fractional while playing), clamped to the clip once it is loaded
//   playing, loop
//   camera   null (frame the character) or { position: [x,y,z], target: [x,y,z] } in world metres
//   params   { key: value } for every parameter of wasm/js/params.mjs
//   terrain  the walk view's ground, brush strokes and contact tags (web/views/walk/terrain-state.mjs)
//   mode     'walk' (the character on the terrain) | 'preroll' (the pre-roll view, web/views/preroll)
//            | 'crowd' (copies of the clip adapted onto the terrain, web/views/crowd)
//   preroll  the pre-roll view's alignment, intermediate shapes and pose fixes (web/views/preroll/preroll-state.mjs)
//   crowd    the crowd mode's seeded layout: count, spacing, jitter, heading jitter, offsets, seed (web/views/crowd/crowd-state.mjs)
import LZString from 'lz-string';
import { paramDefaults, validateParams } from '../../wasm/js/params.mjs';
import { defaultTerrain, validateTerrain } from '../views/walk/terrain-state.mjs';
import { defaultCrowd, validateCrowd } from '../views/crowd/crowd-state.mjs';
import { defaultPreroll, validatePreroll } from '../views/preroll/preroll-state.mjs';
import { urlProblem } from './content.mjs';

export const STATE_VERSION = 1;
export const MAX_HASH_CHARS = 8192;
const HASH_KEY = 's=';
const MAX_JSON_CHARS = 65536;
const MAX_FRAME = 1e7;
const MAX_CLIP = 9999;
const MAX_COORD = 1e6;
export const MODES = ['walk', 'preroll', 'crowd'];

export const defaultContent = () => ({ kind: 'sample', name: 'walk' });

export function defaultState() {
  return { v: STATE_VERSION, content: defaultContent(), clip: 0, frame: 0, playing: true, loop: true, camera: null, params: paramDefaults(), terrain: defaultTerrain(), mode: 'walk', preroll: defaultPreroll(), crowd: defaultCrowd() };
}

const isObject = (v) => typeof v === 'object' && v !== null && !Array.isArray(v);
const show = (v) => {
  const s = typeof v === 'string' ? JSON.stringify(v) : Array.isArray(v) ? 'a list' : isObject(v) ? 'an object' : String(v);
  return s.length > 40 ? s.slice(0, 37) + '...' : s;
};

/** A content descriptor from untrusted input → { content } or { problem }. */
export function validateContent(raw) {
  if (!isObject(raw)) return { problem: `content: expected an object, got ${show(raw)}` };
  if (raw.kind === 'sample') {
    if (typeof raw.name === 'string' && /^[a-z0-9_-]{1,64}$/.test(raw.name)) return { content: { kind: 'sample', name: raw.name } };
    return { problem: `content: bad sample name ${show(raw.name)}` };
  }
  if (raw.kind === 'url') {
    const problem = urlProblem(raw.url);
    return problem ? { problem: `content: ${problem}` } : { content: { kind: 'url', url: raw.url } };
  }
  if (raw.kind === 'local') {
    if (typeof raw.name === 'string' && raw.name.length > 0 && raw.name.length <= 256) return { content: { kind: 'local', name: raw.name } };
    return { problem: `content: bad local file name ${show(raw.name)}` };
  }
  return { problem: `content: unknown kind ${show(raw.kind)}` };
}

function validVec3(v) {
  return Array.isArray(v) && v.length === 3 && v.every((x) => typeof x === 'number' && Number.isFinite(x) && Math.abs(x) <= MAX_COORD);
}

/**
 * Validates an untrusted object as a state → { state, problems }. Each bad field falls back to its
 * default (numbers out of range are clamped); an unknown version gives the default state.
 */
export function validateState(raw) {
  const state = defaultState();
  const problems = [];
  if (!isObject(raw)) return { state, problems: [`expected an object, got ${show(raw)}`] };
  if (raw.v !== STATE_VERSION) return { state, problems: [`link version ${show(raw.v)} is not supported (this page reads version ${STATE_VERSION})`] };

  if (raw.content !== undefined) {
    const c = validateContent(raw.content);
    if (c.content) state.content = c.content;
    else problems.push(c.problem);
  }
  if (raw.clip !== undefined) {
    if (Number.isInteger(raw.clip) && raw.clip >= 0 && raw.clip <= MAX_CLIP) state.clip = raw.clip;
    else problems.push(`clip: expected an integer in [0, ${MAX_CLIP}], got ${show(raw.clip)}`);
  }
  if (raw.frame !== undefined) {
    if (typeof raw.frame === 'number' && Number.isFinite(raw.frame)) {
      state.frame = Math.min(MAX_FRAME, Math.max(0, raw.frame));
      if (state.frame !== raw.frame) problems.push(`frame: ${raw.frame} is out of range, using ${state.frame}`);
    } else problems.push(`frame: expected a number, got ${show(raw.frame)}`);
  }
  if (raw.mode !== undefined) {
    if (MODES.includes(raw.mode)) state.mode = raw.mode;
    else problems.push(`mode: expected one of ${MODES.join(', ')}, got ${show(raw.mode)}`);
  }
  for (const key of ['playing', 'loop']) {
    if (raw[key] === undefined) continue;
    if (typeof raw[key] === 'boolean') state[key] = raw[key];
    else problems.push(`${key}: expected true or false, got ${show(raw[key])}`);
  }
  if (raw.camera !== undefined && raw.camera !== null) {
    if (isObject(raw.camera) && validVec3(raw.camera.position) && validVec3(raw.camera.target))
      state.camera = { position: [...raw.camera.position], target: [...raw.camera.target] };
    else problems.push('camera: expected { position: [x,y,z], target: [x,y,z] } with finite coordinates');
  }
  const p = validateParams(raw.params);
  state.params = p.values;
  problems.push(...p.problems);
  const t = validateTerrain(raw.terrain);
  state.terrain = t.terrain;
  problems.push(...t.problems);
  const pr = validatePreroll(raw.preroll);
  state.preroll = pr.preroll;
  problems.push(...pr.problems);
  const cr = validateCrowd(raw.crowd);
  state.crowd = cr.crowd;
  problems.push(...cr.problems);
  const known = new Set(Object.keys(state));
  for (const key of Object.keys(raw)) if (!known.has(key)) problems.push(`unknown field '${key.slice(0, 40)}' ignored`);
  return { state, problems };
}

/** The hash text (without '#') for a state: versioned JSON, lz-string compressed, URI-safe. */
export function encodeState(state) {
  return HASH_KEY + LZString.compressToEncodedURIComponent(JSON.stringify(state));
}

/**
 * Reads a location hash ('' or '#s=…') → { state, problems, fromLink }. An empty hash is the
 * default state with no problems; anything unreadable is the default state with a problem.
 */
export function decodeHash(hash) {
  const text = String(hash ?? '').replace(/^#/, '');
  if (text === '') return { state: defaultState(), problems: [], fromLink: false };
  const fail = (problem) => ({ state: defaultState(), problems: [problem], fromLink: true });
  if (text.length > MAX_HASH_CHARS) return fail(`the link is too long (${text.length} characters, at most ${MAX_HASH_CHARS} are read)`);
  if (!text.startsWith(HASH_KEY)) return fail('the link does not hold a Rigless view (expected #s=…)');
  let json;
  try {
    json = LZString.decompressFromEncodedURIComponent(text.slice(HASH_KEY.length));
  } catch {
    json = null;
  }
  if (!json) return fail('the link is damaged (it does not decompress)');
  if (json.length > MAX_JSON_CHARS) return fail('the link is too large once decompressed');
  let raw;
  try {
    raw = JSON.parse(json);
  } catch {
    return fail('the link is damaged (its content is not JSON)');
  }
  return { ...validateState(raw), fromLink: true };
}
