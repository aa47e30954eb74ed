// The JS face of the FABRIK solver (wasm/src/ik): a skeleton with joint limits, solved for
// end-effector targets into a pose of local transforms. Every fallible call returns
// { ok: true, ... } or { ok: false, error }; results are JS-owned typed arrays.
import { failure } from './core.mjs';

const DEG = Math.PI / 180;

/** Solver defaults (metres, radians), the same as the C++ FabrikSolver's. */
export const IK_DEFAULTS = Object.freeze({
  tolerance: 1e-3,
  maxIterations: 32,
  fixedRoot: true,
  deadlockWindow: 4,
  deadlockStep: 10 * DEG,
});

/**
 * Limit object → the 16 floats the core reads. Angles in radians.
 *   twist:  [min, max] about the bone axis
 *   swing:  [+u, -u, +v, -v] max swing of the bone in each quadrant of the joint's (u, v) frame
 *   hinge:  { axis: [x, y, z] (joint's local frame), min, max }
 *   length: [minScale, maxScale] of the rest bone length (stretch / squash)
 */
export function limitParams({ twist, swing, hinge, length } = {}) {
  return new Float32Array([
    twist ? 1 : 0, twist?.[0] ?? 0, twist?.[1] ?? 0,
    swing ? 1 : 0, swing?.[0] ?? 0, swing?.[1] ?? 0, swing?.[2] ?? 0, swing?.[3] ?? 0,
    hinge ? 1 : 0, ...(hinge?.axis ?? [1, 0, 0]), hinge?.min ?? 0, hinge?.max ?? 0,
    length?.[0] ?? 1, length?.[1] ?? 1,
  ]);
}

/** A skeleton with per-joint limits living in the core; call dispose() when done. */
export class IkSolver {
  #core;
  #handle;
  #names;
  constructor(core, handle, names) {
    this.#core = core;
    this.#handle = handle;
    this.#names = names;
  }

  /** Joint names, index = joint index. */
  get jointNames() {
    return this.#names;
  }

  /** Joint index for a name or an index; -1 when absent. */
  jointIndex(joint) {
    if (typeof joint === 'number') return Number.isInteger(joint) && joint >= 0 && joint < this.#names.length ? joint : -1;
    return this.#names.indexOf(joint);
  }

  /** Sets the limits of one joint (see limitParams) → { ok } or { ok: false, error } (e.g. min > max). */
  setLimits(joint, limits) {
    const j = this.jointIndex(joint);
    if (j < 0) return failure(`limits: '${joint}' is not a joint of the skeleton`);
    return this.#call(() => this.#handle.setLimits(j, limitParams(limits)));
  }

  /** Removes every limit (free rotation, rest bone lengths). */
  clearLimits() {
    this.#handle.clearLimits();
  }

  /** Float32Array #J*9: bone axis, u, v of each joint's limit frame, in the joint's local frame. */
  jointFrames() {
    return this.#handle.jointFrames();
  }

  /**
   * Solves the skeleton for end-effector targets.
   *   effectors: [{ joint: name | index, target: [x, y, z] (model space),
   *                 orientation?: [x, y, z, w] (model rotation), chainRoot?: name | index }]
   *   pose?: Float32Array #J*10 local start pose (restLocal layout; default the rest pose)
   *   tolerance, maxIterations, fixedRoot, deadlockWindow, deadlockStep: see IK_DEFAULTS
   * → { ok, local: Float32Array #J*10, modelPositions: Float32Array #J*3, residuals: Float32Array #E,
   *     iterations, deadlockRestarts, converged } or { ok: false, error }
   */
  solve({ effectors = [], pose = null, ...options } = {}) {
    const n = effectors.length;
    const joints = new Int32Array(n);
    const targets = new Float32Array(n * 3);
    const orientations = new Float32Array(n * 4).fill(NaN);
    const roots = new Int32Array(n).fill(-1);
    for (let i = 0; i < n; i++) {
      const e = effectors[i];
      joints[i] = this.jointIndex(e.joint);
      if (joints[i] < 0) return failure(`IK effector ${i}: '${e.joint}' is not a joint of the skeleton`);
      if (!e.target || e.target.length !== 3) return failure(`IK effector ${i} ('${e.joint}'): target must be [x, y, z]`);
      targets.set(e.target, i * 3);
      if (e.orientation) orientations.set(e.orientation, i * 4);
      if (e.chainRoot !== undefined) {
        roots[i] = this.jointIndex(e.chainRoot);
        if (roots[i] < 0) return failure(`IK effector ${i}: chain root '${e.chainRoot}' is not a joint of the skeleton`);
      }
    }
    return this.#call(() =>
      this.#handle.solve(joints, targets, orientations, roots, pose ?? new Float32Array(0), optionArray(options)),
    );
  }

  /**
   * Benchmark loop inside the core: one effector solved towards each target of a Float32Array #T*3,
   * every solve from the rest pose. → { ok, solves, iterations (mean), meanResidual, maxResidual }
   */
  solveMany(joint, targets, { chainRoot, ...options } = {}) {
    const j = this.jointIndex(joint);
    if (j < 0) return failure(`IK effector: '${joint}' is not a joint of the skeleton`);
    const root = chainRoot === undefined ? -1 : this.jointIndex(chainRoot);
    return this.#call(() => this.#handle.solveMany(j, root, targets, optionArray(options)));
  }

  /**
   * A prepared solver for one effector's chain (up to chainRoot, default the skeleton root), with a
   * fixed base and free rotations (length limits apply; a rotation limit on the chain is refused):
   * the same results as solve() with that one effector, for many targets (a drag, a benchmark).
   * Limits and start pose are taken now. `pose`, options: as solve()'s (fixedRoot must be true).
   * → { ok, chain: IkChain } or { ok: false, error }
   */
  chain(joint, { chainRoot, pose = null, ...options } = {}) {
    const j = this.jointIndex(joint);
    if (j < 0) return failure(`IK chain: '${joint}' is not a joint of the skeleton`);
    const root = chainRoot === undefined ? -1 : this.jointIndex(chainRoot);
    if (root < 0 && chainRoot !== undefined) return failure(`IK chain: chain root '${chainRoot}' is not a joint of the skeleton`);
    const module = this.#core.module;
    const handle = new module.IkChainHandle();
    const r = this.#call(() => handle.prepare(this.#handle, j, root, pose ?? new Float32Array(0), optionArray(options)));
    if (!r.ok) {
      handle.delete();
      return r;
    }
    return { ok: true, chain: new IkChain(this.#core, handle, r.joints) };
  }

  dispose() {
    this.#handle?.delete();
    this.#handle = null;
  }

  #call(fn) {
    try {
      return fn();
    } catch (e) {
      this.#core.broken = true;
      return failure(`internal error in the core: ${e?.message ?? e}`);
    }
  }
}

/**
 * One effector's chain, prepared in the core (see IkSolver.chain). A solve passes three numbers
 * and reads its results from the WASM heap: no array conversion, no allocation in the core.
 * Call dispose() when done.
 */
export class IkChain {
  #handle;
  #views = {};
  constructor(core, handle, joints) {
    this.#handle = handle;
    /** Int32Array #K: the chain's joints, base first, effector last. */
    this.joints = joints;
  }

  /**
   * Solves towards a model-space target. → residual (metres, >= 0; -1 for a non-finite target);
   * then `result` and `positions` describe this solve.
   */
  solve(x, y, z) {
    return this.#handle.solve(x, y, z);
  }

  /** Of the last solve: { residual, iterations, deadlockRestarts, converged }. */
  get result() {
    const r = this.#view('result');
    return { residual: r[0], iterations: r[1], deadlockRestarts: r[2], converged: r[3] === 1 };
  }

  /** Float32Array #K*3: model positions of the chain's joints after the last solve. A view into
   * the core, overwritten by the next solve: copy it to keep it. */
  get positions() {
    return this.#view('positions');
  }

  /**
   * The pose of the last solve (its local rotations keep the start pose's twist; off the chain,
   * the start pose). → { local: Float32Array #J*10, modelPositions: Float32Array #J*3, residual
   * (measured on its FK) }; the arrays are views into the core, overwritten by the next pose().
   */
  pose() {
    const residual = this.#handle.pose();
    return { local: this.#view('local'), modelPositions: this.#view('modelPositions'), residual };
  }

  /**
   * Solves towards each target of a Float32Array #T*3 in one call into the core.
   * → { ok, solves, iterations (mean), meanResidual, maxResidual } or { ok: false, error }
   */
  solveMany(targets) {
    if (!(targets?.length % 3 === 0)) return failure('IK chain: targets must be #T*3 numbers');
    let batch = this.#views.batch;  // reallocated for a new count, fetched again once detached
    if (batch?.length !== targets.length) this.#views.batch = batch = this.#handle.batch(targets.length / 3);
    batch.set(targets);
    if (this.#handle.solveBatch() < 0) return failure('IK chain: a target is not a finite position');
    const s = this.#view('stats');
    return { ok: true, solves: s[0], iterations: s[1], meanResidual: s[2], maxResidual: s[3] };
  }

  dispose() {
    this.#handle?.delete();
    this.#handle = null;
  }

  // A view into the WASM heap; fetched again once a memory growth has detached it.
  #view(name) {
    let v = this.#views[name];
    if (!v || v.buffer.byteLength === 0) {
      v = this.#handle[name]();
      this.#views[name] = v;
    }
    return v;
  }
}

function optionArray(options) {
  const o = { ...IK_DEFAULTS, ...options };
  return new Float32Array([o.tolerance, o.maxIterations, o.fixedRoot ? 1 : 0, o.deadlockWindow, o.deadlockStep]);
}

/**
 * A solver for a skeleton given as arrays: names #J, parents #J (-1 = root, parents first),
 * restLocal Float32Array #J*10 (translation xyz, quaternion xyzw, scale xyz).
 * → { ok, ik: IkSolver } or { ok: false, error } (e.g. cyclic parents)
 */
export function createIk(core, { names, parents, restLocal }) {
  if (!Array.isArray(names) || !parents || !restLocal) return failure('skeleton: expected names, parents and restLocal');
  const handle = new core.module.IkHandle();
  try {
    const r = handle.setSkeleton(names, Array.from(parents), restLocal);
    if (!r.ok) {
      handle.delete();
      return failure(r.error);
    }
  } catch (e) {
    handle.delete();
    core.broken = true;
    return failure(`internal error in the core: ${e?.message ?? e}`);
  }
  return { ok: true, ik: new IkSolver(core, handle, [...names]) };
}

/** A solver for an asset's skeleton (see Asset in core.mjs). */
export function createIkFromAsset(core, asset) {
  const { jointNames, parents } = asset.info;
  return createIk(core, { names: jointNames, parents, restLocal: asset.restLocal() });
}
