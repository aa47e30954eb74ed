// Pre-roll by Poisson shape interpolation (Xu et al. 2006; seed section 5.3) over the core.
// Shapes are flat arrays: positions Float32Array #V*3 (metres, model space), triangles
// Uint32Array #F*3 shared by every shape. Every fallible call returns { ok: true, ... } or
// { ok: false, error }; arrays returned are copies owned by JS.
import { failure, guarded } from './core.mjs';

/** A prepared pre-roll: the neutral's Laplacian is factorised once, frames are back-substitutions. */
export class Preroll {
  #core;
  #handle;
  #info;
  constructor(core, handle) {
    this.#core = core;
    this.#handle = handle;
    this.#info = handle.info();
  }
  /**
   * { alignment: Float32Array 16 (column-major matrix applied to the neutral), factorSeconds,
   *   keyFrames: [frame of each key: neutral (= hold), intermediates, target (= N)], givenKeyFrames
   *   (the same without the proposals options.intermediates 'auto' added), proposals: [{ segment (of
   *   the given keys), frame, areaP95Before (that frame as interpolated), areaP95After (fitted) }], closed,
   *   matchFrames (frames of the velocity match with options.shotNext, else 0),
   *   vertices, triangles, nearPi: [{ segment, fromFrame, toFrame, nearPiFaces, longWayFaces,
   *   maxAngleDegrees, centre: Float32Array 3, faces: Uint32Array }] }
   */
  get info() {
    return this.#info;
  }
  /**
   * One frame (0..N) → { ok, positions: Float32Array #V*3, faceDeviation: Float32Array #F (relative
   * area deviation against the linear interpolation of each face's area between the keys),
   * measures: { segment, t, areaP95, areaMax, area, volume, volumeDeviation } }.
   */
  frame(f, method = 'poisson') {
    return guarded(this.#core, () => this.#handle.frame(f, method));
  }
  /**
   * All frames → { ok, positions: Float32Array (N+1)*#V*3, measures: [per frame as in frame()],
   * areaP95 (pooled over in-between frames), volumeDeviationMax, stepRatio (largest / median
   * per-frame max vertex step), secondsPerFrame, selfIntersections: [{ frame, pairs, faces:
   * Uint32Array, centre: Float32Array 3 }] (in-between frames whose triangles cross where the keys
   * around them do not; triangles sharing a vertex or a rest position never count; empty when
   * options.crossings is false, which saves a grid pass per frame) }.
   */
  sequence(method = 'poisson', { crossings = true } = {}) {
    return guarded(this.#core, () => this.#handle.sequence(method, crossings));
  }
  /**
   * A proposed intermediate shape for segment s of the given keys: the sign-consistent frame of the
   * largest area deviation, fitted rigidly (its faces' rotations made to agree) → { ok, segment,
   * frame, positions, areaP95Before, areaP95After } (the one in info.proposals when there is one).
   */
  propose(segment) {
    return guarded(this.#core, () => this.#handle.propose(segment));
  }
  /** Frame f as OBJ bytes (the core's exporter) → { ok, bytes: Uint8Array }. */
  exportObj(f, method = 'poisson', name = 'preroll') {
    return guarded(this.#core, () => this.#handle.exportObj(f, method, name));
  }
  /** Any shape of this topology (Float32Array #V*3, e.g. a proposal) as OBJ bytes → { ok, bytes }. */
  shapeObj(positions, name = 'shape') {
    return guarded(this.#core, () => this.#handle.shapeObj(positions, name));
  }
  /**
   * The sequence as GLB bytes: frame 0 as the mesh, frames 1..N as morph targets, and one
   * animation `name` (duration N / fps) whose one-hot morph weights play frame f at f / fps → { ok, bytes }.
   */
  exportGlb(method = 'poisson', name = 'preroll', fps = 30) {
    return guarded(this.#core, () => this.#handle.exportGlb(method, name, fps));
  }
  /** Evaluates all frames `repeats` times inside the core; returns the frame count (benchmark). */
  throughput(method, repeats) {
    return this.#handle.throughput(method, repeats);
  }
  dispose() {
    this.#handle?.delete();
    this.#handle = null;
  }
}

/**
 * Prepares a pre-roll.
 * options: { neutral, triangles, target, targetTriangles?, via?: [{ name, positions, triangles?, frame }],
 *   frames (N), hold = 0, settle = 0 (the last frames slow to rest at the target; not with shotNext),
 *   ease = 'linear' | 'smooth', align = 'auto' | 'similarity' | 'none' | 'matrix',
 *   matrix?: 16 numbers column-major, path = 'consistent' | 'shortest', nearPiDegrees = 165,
 *   intermediates = 'auto' (a segment with faces near pi gets its proposal, propose(), as a key of
 *   the Poisson route) | 'none',
 *   volume = 'keep' (each closed shell's enclosed volume follows the linear interpolation of the
 *   keys' volumes: a constrained Poisson solve) | 'free' (the paper's unconstrained solve),
 *   shotNext?: Float32Array #V*3, the shot's frame after the target (then the last matchFrames = 8
 *   frames blend in the shot's per-vertex velocity (shotNext - target) * shotStep, so the pre-roll
 *   meets the shot moving instead of stopping; the last step equals it exactly), shotNextTriangles?,
 *   shotStep = 1 (pre-roll fps / shot fps) }
 * → { ok, preroll: Preroll } or { ok: false, error } (mismatched topology, degenerate triangles,
 *   bad frame numbers are errors naming the shape).
 */
export function createPreroll(core, options) {
  return guarded(core, () => {
    const handle = new core.module.PrerollHandle();
    const r = handle.setup(options);
    if (!r.ok) {
      handle.delete();
      return failure(r.error);
    }
    return { ok: true, preroll: new Preroll(core, handle) };
  });
}

/**
 * The generated test tube (closed, along +Y from 0): options { radius = 1, length = 10,
 * segments = 32, rings = 48, bend = 0, twist = 0 } (degrees; bend about a point at 30% of the
 * length, bend and twist blended in between 30% and 70%) → { ok, positions, triangles, target }.
 */
export function makeTube(core, options = {}) {
  return guarded(core, () => core.module.prerollTube(options));
}

/**
 * The generated mannequin case: the built-in mannequin at rest and with its left arm raised
 * overhead by its own skin; options { degrees = 130 } (shoulder turn up from the A-pose's 45°
 * below horizontal) → { ok, positions, triangles, target }.
 */
export function makeMannequinArm(core, options = {}) {
  return guarded(core, () => core.module.prerollMannequinArm(options));
}

/** The first mesh of an imported asset as a pre-roll shape: { positions, triangles } or an error value. */
export function shapeOfAsset(asset, what, meshIndex = 0) {
  const m = asset.mesh(meshIndex);
  if (!m) return failure(`${what}: no mesh ${meshIndex} in the file`);
  return { ok: true, positions: m.positions, triangles: m.indices, name: m.name };
}

/**
 * The velocity match's figure: the largest per-vertex distance between the last pre-roll step
 * (frames N-1 -> N of positions, (N+1)*#V*3) and the shot's first step (shot - target, #V*3 each,
 * times shotStep = pre-roll fps / shot fps), over the largest shot step; 0 when the velocity is met.
 */
export function lastStepMismatch(positions, target, shot, shotStep) {
  const n = target.length, last = positions.length - n;
  let worst = 0, scale = 0;
  for (let i = 0; i < n; i += 3) {
    const d = [0, 1, 2].map((c) => (shot[i + c] - target[i + c]) * shotStep);
    const e = [0, 1, 2].map((c) => positions[last + i + c] - positions[last - n + i + c] - d[c]);
    worst = Math.max(worst, Math.hypot(...e));
    scale = Math.max(scale, Math.hypot(...d));
  }
  return scale > 0 ? worst / scale : 0;
}
