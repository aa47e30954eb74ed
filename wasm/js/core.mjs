// The one JS face of the C++ core, shared by the page, the CLI and the tests.
// It loads the same rigless_core.wasm everywhere: in the browser the glue fetches it next to
// itself; in Node we hand it the bytes (Emscripten 3.1.6 predates Node's global fetch).
import createRiglessCore from './generated/rigless_core.mjs';
import { hasWasmSimd, SIMD_MISSING } from './simd.mjs';

const isNode = typeof process !== 'undefined' && !!process.versions?.node && typeof window === 'undefined';

async function instantiate() {
  if (!hasWasmSimd()) throw new Error(SIMD_MISSING);
  if (!isNode) return createRiglessCore();
  const { readFileSync } = await import(/* @vite-ignore */ 'node:fs');
  const wasmBinary = readFileSync(new URL('./generated/rigless_core.wasm', import.meta.url));
  return createRiglessCore({ wasmBinary });
}

/** An error value: every fallible call returns { ok: true, ... } or { ok: false, error }. */
export const failure = (error) => ({ ok: false, error: String(error) });

/** Runs a call into the module; an abort (out of memory, a bug) becomes an error value. */
export function guarded(core, fn) {
  try {
    return fn();
  } catch (e) {
    core.broken = true; // an aborted module cannot be trusted again: the next loadCore() makes a new one
    return failure(`internal error in the core: ${e?.message ?? e}`);
  }
}

/** An imported or generated asset: a skeleton with clips and/or meshes, living in the core. */
export class Asset {
  #core;
  #handle;
  #info;
  constructor(core, handle) {
    this.#core = core;
    this.#handle = handle;
    this.#info = handle.info();
  }
  /** { format, unitScale, figureHeight, jointNames, parents, clips:[{name,fps,frames,duration}], meshes, notes } */
  get info() {
    return this.#info;
  }
  /** Float32Array #J*10: translation xyz, quaternion xyzw, scale xyz (local to parent). */
  restLocal() {
    return this.#handle.restLocal();
  }
  /** Float32Array #frames*#J*10, layout as restLocal. */
  clipLocal(clip = 0) {
    return this.#handle.clipLocal(clip);
  }
  /** Float32Array #J*16 column-major model-space matrices at a fractional frame. */
  modelMatrices(clip, frame) {
    return this.#handle.modelMatrices(clip, frame);
  }
  /** Float32Array #frames*#J*16: modelMatrices of every frame of a clip, in one call. */
  clipModelMatrices(clip = 0) {
    return this.#handle.clipModelMatrices(clip);
  }
  /** Float32Array #frames*#J*3 model-space joint positions. */
  modelPositions(clip = 0) {
    return this.#handle.modelPositions(clip);
  }
  /** Runs FK over all frames `repeats` times inside the core; returns joint transforms computed. */
  fkThroughput(clip, repeats) {
    return this.#handle.fkThroughput(clip, repeats);
  }
  /** { name, positions, indices, normals?, uvs?, skinJoints?, skinWeights?, inverseBind?, morphTargets } */
  mesh(index = 0) {
    return this.#handle.mesh(index);
  }
  /** format 'glb' | 'bvh' | 'obj' → { ok, bytes: Uint8Array } or { ok: false, error } */
  export(format, clip = -1) {
    return guarded(this.#core, () => this.#handle.exportAs(format, clip));
  }
  dispose() {
    this.#handle?.delete();
    this.#handle = null;
  }
  /** The core-side AssetHandle, for job modules (terrain) that pass an asset back into the core. */
  get handle() {
    return this.#handle;
  }
}

export class Core {
  #module;
  broken = false;
  filesRead = 0; // loadAsset calls so far (the page's tests check that it reads each file once)
  constructor(module) {
    this.#module = module;
  }
  /** Imports BVH / GLB / glTF / OBJ bytes → { ok, asset } or { ok: false, error }. */
  loadAsset(bytes, fileName, { unitScale = 0 } = {}) {
    if (!(bytes instanceof Uint8Array)) return failure(`${fileName}: expected file bytes`);
    this.filesRead++;
    return this.#fill(fileName, (h) => h.load(bytes, fileName, unitScale));
  }
  /** A built-in sample made by the core ("walk", "mannequin"). */
  sample(name) {
    return this.#fill(name, (h) => h.makeSample(name));
  }
  sampleNames() {
    return this.#module.sampleNames();
  }
  /** Eigen's vector instruction sets in this build ("SSE, SSE2, ..." on WASM SIMD), or "none". */
  simdInstructionSets() {
    return this.#module.simdInstructionSets();
  }

  /** The input limits of the core (src/core/limits.h): { fileBytes, vertices, triangles, frames, joints, clipTransforms, accessorElements, linkChars }. */
  limits() {
    return this.#module.coreLimits();
  }
  /**
   * The WASM heap now: { allocated (bytes in live malloc blocks), footprint (bytes malloc took
   * from sbrk), memoryBytes (the whole linear memory; it only grows) }.
   */
  heap() {
    return { ...this.#module.coreHeap(), memoryBytes: this.#module.HEAP8.buffer.byteLength };
  }
  /** The Emscripten module, for the job modules (ik, terrain, preroll) that extend this API. */
  get module() {
    return this.#module;
  }
  #fill(what, call) {
    return guarded(this, () => {
      const handle = new this.#module.AssetHandle();
      const r = call(handle);
      if (!r.ok) {
        handle.delete();
        return failure(r.error);
      }
      return { ok: true, asset: new Asset(this, handle) };
    });
  }
}

let current = null;
/** The shared core instance (made again if a previous one aborted). */
export async function loadCore() {
  if (!current || (await current).broken) current = instantiate().then((m) => new Core(m));
  return current;
}
