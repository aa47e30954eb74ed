// The walk view's adapt: the state's terrain built as a ground (a preset laid along the walk, or a
// loaded mesh, plus brush strokes as a height field), the clip adapted onto it, the result as the
// adapted clip's local transforms. Core calls only (no three.js, no DOM): the page runs it in a Web
// Worker (adapt-worker.mjs) and on the main thread where no worker can start; both put those
// transforms on the page's own asset of the input (adaptedAsset), so both show the same result.
import { Asset, failure, guarded } from '../../../wasm/js/core.mjs';
import { adapt, analyse, groundFromAsset, groundFromPreset, placePreset } from '../../../wasm/js/terrain.mjs';
import { paintedGround } from './painted-ground.mjs';
import { presetOf } from './terrain-state.mjs';

const MARGIN = 2; // metres of ground around the walk's root path
const PAINT_SAMPLES = 400; // at most this many height-field samples a side once strokes are painted

/** xz bounds of the root path of `clip`, padded: { x0, x1, z0, z1 }. */
function walkBounds(asset, clip, margin = MARGIN) {
  const p = asset.modelPositions(clip);
  const J = asset.info.parents.length;
  let x0 = Infinity, x1 = -Infinity, z0 = Infinity, z1 = -Infinity;
  for (let i = 0; i < p.length; i += J * 3) {
    x0 = Math.min(x0, p[i]); x1 = Math.max(x1, p[i]);
    z0 = Math.min(z0, p[i + 2]); z1 = Math.max(z1, p[i + 2]);
  }
  return { x0: x0 - margin, x1: x1 + margin, z0: z0 - margin, z1: z1 + margin };
}

/**
 * A ground file's bytes (OBJ / GLB / glTF) as a ground → { ok, ground } or { ok: false, error } naming
 * the file. A ground whose area mostly faces ±Z is turned to Y-up (ground.conversion says so).
 */
export function groundFromFile(core, { bytes, name }) {
  const loaded = core.loadAsset(bytes, name);
  if (!loaded.ok) return loaded;
  const r = groundFromAsset(core, loaded.asset, name, { up: 'auto' });
  loaded.asset.dispose();
  return r;
}

/**
 * The ground for a terrain state: { ok, ground, shared? } or { ok: false, error }.
 * asset/clip: the walk the preset is laid along (as the adaptation with the terrain parameters
 * `params` walks it); meshGround: the loaded ground (kind 'mesh') or null;
 * shared: the ground is meshGround itself (the caller must not dispose it).
 */
export function buildGround(core, asset, clip, terrain, meshGround, params = {}) {
  let base;
  if (terrain.kind === 'mesh') {
    if (!meshGround) return { ok: false, error: `the ground file '${terrain.meshName}' is not in this browser: load it again` };
    if (!terrain.strokes.length) return { ok: true, ground: meshGround, shared: true };
    base = meshGround;
  } else {
    const placed = placePreset(core, asset, presetOf(terrain), { clip, ahead: terrain.ahead, params });
    if (!placed.ok) return placed;
    // Just the walk's ground: a preset is square about its origin, and a smaller one leaves the
    // figure against the sky (readable) rather than against ground far behind it.
    const b = walkBounds(asset, clip, 1);
    const [ox, , oz] = placed.preset.origin;
    const extent = Math.max(2, ...[[b.x0, b.z0], [b.x0, b.z1], [b.x1, b.z0], [b.x1, b.z1]].map(([x, z]) => Math.max(Math.abs(x - ox), Math.abs(z - oz))));
    const r = groundFromPreset(core, { ...placed.preset, extent });
    if (!r.ok || !terrain.strokes.length) return r;
    base = r.ground;
  }
  const r = paintedGround(core, base, terrain.strokes, walkBounds(asset, clip), PAINT_SAMPLES);
  if (base !== meshGround) base.dispose();
  return r;
}

/** The state's tags (by foot joint name, as links keep them) → the core's (by point index). */
function coreTags(core, asset, clip, params, tags) {
  if (!tags.length) return [];
  const an = analyse(core, asset, { clip, params });
  const index = new Map((an.ok ? an.points : []).map((p, i) => [p.name, i]));
  return tags.filter((t) => index.has(t.point)).map((t) => ({ ...t, point: index.get(t.point) }));
}

/**
 * Adapts clip `clip` of `asset` onto the terrain state `terrain` with the terrain parameters
 * `params` ({ 'terrain.x': v }) → { ok, local: Float32Array #frames*#J*10 (the adapted clip,
 * clipLocal's layout), report, groundMesh: { positions, indices } } or { ok: false, error }.
 * stage(name) is called as each stage starts ('ground', 'adapting', 'copying the result').
 */
export function adaptWalk(core, asset, { clip, terrain, params }, meshGround, stage = () => {}) {
  stage('ground');
  const g = buildGround(core, asset, clip, terrain, meshGround, params);
  if (!g.ok) return { ok: false, error: `Terrain: ${g.error}` };
  const groundMesh = g.ground.mesh();
  const groundConversion = terrain.kind === 'mesh' && meshGround?.conversion
    ? `The ground file ${terrain.meshName} was ${meshGround.conversion}: its area mostly faces ±Z.` : '';
  stage('adapting');
  const r = adapt(core, asset, g.ground, { clip, params, tags: coreTags(core, asset, clip, params, terrain.tags) });
  if (!g.shared) g.ground.dispose();
  if (!r.ok) return { ok: false, error: `Adapting to the terrain failed: ${r.error}` };
  stage('copying the result');
  const local = r.asset.clipLocal(0);
  r.asset.dispose();
  return { ok: true, local, report: { ...r.report, groundConversion }, groundMesh };
}

/**
 * The adapted asset on `core` without reading a file: `input` (the same content the adapt read,
 * loaded in this core) with clip `clip` holding adaptWalk's `local` as its only clip
 * → { ok, asset } or { ok: false, error }.
 */
export function adaptedAsset(core, input, clip, local) {
  return guarded(core, () => {
    const out = new core.module.AssetHandle();
    const r = core.module.assetWithClipLocal(out, input.handle, clip, local);
    if (!r.ok) {
      out.delete();
      return failure(r.error);
    }
    return { ok: true, asset: new Asset(core, out) };
  });
}
