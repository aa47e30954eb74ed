// Terrain adaptation and footstep cleanup (SAUCE D5.9 §4.1) over the core: grounds with ray
// casts, the clip analysis (capture floor, T-pose, contacts), single stages for inspection and
// the whole adapt job. Every call returns { ok: true, ... } or { ok: false, error }.
import { Asset, failure, guarded } from './core.mjs';
import { validateParams } from './params.mjs';


/**
 * The core-side parameter object from registry values: { 'terrain.speedThreshold': 0.4, ... }
 * (or short names { speedThreshold: 0.4 }); missing ones take their registry default.
 * Returns { params, problems } where problems lists what was clamped or dropped.
 */
export function terrainParams(values = {}) {
  const keyed = {};
  for (const [k, v] of Object.entries(values)) keyed[k.includes('.') ? k : `terrain.${k}`] = v;
  const { values: all, problems } = validateParams(keyed);
  const params = {};
  for (const [k, v] of Object.entries(all)) if (k.startsWith('terrain.')) params[k.slice(8)] = v;
  return { params, problems };
}

/** Registry defaults of the terrain group, short names. */
export const terrainDefaults = () => terrainParams({}).params;

/** A ground: triangles with a bounding-volume tree. */
export class Ground {
  #handle;
  constructor(core, handle) {
    this.#handle = handle;
  }
  get triangleCount() {
    return this.#handle.triangleCount();
  }
  get nodeCount() {
    return this.#handle.nodeCount();
  }
  /**
   * points: Float32Array #N*3 → { hit: Uint8Array, points, normals: Float32Array #N*3, nodesVisited: Int32Array }
   * direction [x, y, z] (default down), above / below: the vertical window around each point (m).
   */
  project(points, { direction = [0, -1, 0], above = 0.5, below = 3 } = {}) {
    const [x, y, z] = direction;
    return this.#handle.project(Float32Array.from(points), { x, y, z, above, below });
  }
  /** { positions: Float32Array #V*3, indices: Uint32Array #F*3 } */
  mesh() {
    return this.#handle.mesh();
  }
  get handle() {
    return this.#handle;
  }
  dispose() {
    this.#handle?.delete();
    this.#handle = null;
  }
}

function makeGround(core, fill) {
  return guarded(core, () => {
    const h = new core.module.GroundHandle();
    const r = fill(h);
    if (!r.ok) {
      h.delete();
      return failure(r.error);
    }
    return { ok: true, ground: new Ground(core, h) };
  });
}

/**
 * The meshes of a loaded asset (OBJ / GLB / glTF) as a ground. frame { up: 'y' | 'z' | 'auto',
 * unitScale } turns a Z-up ground to Y-up ('auto': when most of its area faces ±Z) and scales it
 * to metres; the result's `conversion` then says what was done ('' for nothing).
 */
export function groundFromAsset(core, asset, name = 'ground', frame = null) {
  if (!frame) return makeGround(core, (h) => h.fromAsset(asset.handle, name));
  let conversion = '';
  const r = makeGround(core, (h) => {
    const f = h.fromAssetInFrame(asset.handle, name, { up: frame.up ?? 'y', unitScale: frame.unitScale ?? 1 });
    conversion = f.conversion ?? '';
    return f;
  });
  if (r.ok) r.ground.conversion = conversion;
  return r.ok ? { ...r, conversion } : r;
}

/**
 * A generated ground: { kind: 'flat'|'stairs'|'slope'|'bumps', origin: [x,y,z], heading (rad),
 * extent, riser, tread, count, slopeDegrees, slopeLength, amplitude, wavelength, spacing }.
 */
export const groundFromPreset = (core, preset) => makeGround(core, (h) => h.fromPreset(preset));

/** heights: #nx*#nz row-major along x, at x0 + ix*dx, z0 + iz*dz. */
export const groundFromHeightField = (core, heights, nx, nz, x0, z0, dx, dz) =>
  makeGround(core, (h) => h.fromHeightField(Float32Array.from(heights), nx, nz, x0, z0, dx, dz));

/**
 * A preset laid along the walk the adaptation with `params` makes of the clip (an in-place cycle
 * walked forward), `ahead` metres in front of its start on its capture floor (origin, heading set).
 */
export function placePreset(core, asset, preset, { clip = 0, ahead = 1, params = {} } = {}) {
  return guarded(core, () => {
    const r = core.module.terrainPlacePreset(asset.handle, clip, preset, ahead, terrainParams(params).params);
    return r.ok ? { ok: true, preset: { ...preset, origin: r.origin, heading: r.heading } } : failure(r.error);
  });
}

/** The critically damped spring filter the root projection uses, on any signal (Float32Array). */
export const springFilter = (core, values, halflife, fps) =>
  core.module.terrainSpring(Float32Array.from(values), halflife, fps);

/** Default parameters as the C++ core has them (for checking they mirror the registry). */
export const coreTerrainDefaults = (core) => core.module.terrainDefaults();

/**
 * Stages 2 and 4 on the clip as the adaptation walks it (an in-place cycle walked forward): { ok, firstFrame, floor: {slopeX, slopeZ, offset, pivotX, pivotZ}
 * (y = slopeX (x - pivotX) + slopeZ (z - pivotZ) + offset), hip, legs,
 * points: [{ name, role, leg, joint, derived, offset, clearance, ranges: [[first, last]] }], notes }.
 * feet: [{ ankle, heel, ball, toe }] joint names (default: mapped from names);
 * tags: [{ point, first, last, down }] manual contacts that win over detection.
 */
export function analyse(core, asset, { clip = 0, params = {}, feet = [], tags = [] } = {}) {
  const p = terrainParams(params).params;
  return guarded(core, () => core.module.terrainAnalyse(asset.handle, clip, p, feet, tags));
}

/** Stage 3: { ok, offsets: Float32Array #frames, hip: Float32Array #frames*3 }. */
export function rootOffsets(core, asset, ground, { clip = 0, params = {} } = {}) {
  const p = terrainParams(params).params;
  return guarded(core, () => core.module.terrainRootOffsets(asset.handle, clip, ground.handle, p));
}

/**
 * Stage 6: sockets, targets Float32Array #L*#frames*3, radius #L; bent #L*#frames the input's
 * socket-ankle distances (default: straight legs); maxAccel m/frame² of the drop (0: none)
 * → { ok, offsets: Float32Array #frames*3 }.
 */
export const hipOffsets = (core, sockets, targets, radius, halflife, fps, { bent = [], maxAccel = 0 } = {}) =>
  guarded(core, () =>
    core.module.terrainHipOffsets(Float32Array.from(sockets), Float32Array.from(targets), Float32Array.from(radius), Float32Array.from(bent), halflife, fps, maxAccel),
  );

/**
 * The whole pipeline → { ok, asset (the adapted clip on the input's skeleton and meshes), report }
 * where report = the analysis plus params, rootOffset, hipOffset, ankleTargets, pivots, metrics,
 * timings and problems (parameters clamped or dropped).
 */
export function adapt(core, asset, ground, { clip = 0, params = {}, feet = [], tags = [] } = {}) {
  const { params: p, problems } = terrainParams(params);
  return guarded(core, () => {
    const out = new core.module.AssetHandle();
    const r = core.module.terrainAdapt(out, asset.handle, clip, ground.handle, p, feet, tags);
    if (!r.ok) {
      out.delete();
      return failure(r.error);
    }
    return { ok: true, asset: new Asset(core, out), report: { ...r, problems } };
  });
}

