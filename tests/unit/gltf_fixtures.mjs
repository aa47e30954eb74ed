// Small glTF files built byte by byte for the glTF tests, plus readers for real GLB/glTF JSON
// so tests can check the core's import against the file itself.
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

/** Builds a glTF document whose one buffer is embedded; `glb()` or `gltf()` gives the bytes. */
export class GltfDoc {
  constructor() {
    this.json = { asset: { version: '2.0' }, scene: 0, scenes: [{ nodes: [] }], nodes: [], accessors: [], bufferViews: [] };
    this.chunks = [];
    this.length = 0;
  }
  /** Appends raw bytes as a buffer view (4-byte aligned); returns its index. */
  view(bytes, extra = {}) {
    const u8 = new Uint8Array(bytes.buffer ?? bytes, bytes.byteOffset ?? 0, bytes.byteLength ?? bytes.length);
    const pad = (4 - (this.length % 4)) % 4;
    if (pad) this.chunks.push(new Uint8Array(pad));
    this.length += pad;
    this.json.bufferViews.push({ buffer: 0, byteOffset: this.length, byteLength: u8.length, ...extra });
    this.chunks.push(u8.slice());
    this.length += u8.length;
    return this.json.bufferViews.length - 1;
  }
  /** A tightly packed accessor over a typed array; returns its index. */
  accessor(array, type, extra = {}) {
    const componentType = {
      Float32Array: 5126, Uint8Array: 5121, Int8Array: 5120, Uint16Array: 5123, Int16Array: 5122, Uint32Array: 5125,
    }[array.constructor.name];
    const width = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 }[type];
    this.json.accessors.push({ bufferView: this.view(array), componentType, type, count: array.length / width, ...extra });
    return this.json.accessors.length - 1;
  }
  node(n) {
    this.json.nodes.push(n);
    return this.json.nodes.length - 1;
  }
  #binary() {
    const out = new Uint8Array(Math.ceil(this.length / 4) * 4);
    let at = 0;
    for (const c of this.chunks) out.set(c, at), (at += c.length);
    return out;
  }
  /** glTF JSON with the buffer as a base64 data URI. */
  gltf() {
    const bin = this.#binary();
    const uri = 'data:application/octet-stream;base64,' + Buffer.from(bin).toString('base64');
    return new TextEncoder().encode(JSON.stringify({ ...this.json, buffers: [{ byteLength: bin.length, uri }] }));
  }
  glb() {
    const bin = this.#binary();
    return packGlb({ ...this.json, buffers: [{ byteLength: bin.length }] }, bin);
  }
}

/** A GLB from a JSON object and a binary chunk. */
export function packGlb(json, bin) {
  let text = new TextEncoder().encode(JSON.stringify(json));
  const jsonLen = Math.ceil(text.length / 4) * 4;
  const binLen = bin ? Math.ceil(bin.length / 4) * 4 : 0;
  const total = 12 + 8 + jsonLen + (bin ? 8 + binLen : 0);
  const out = new Uint8Array(total);
  const dv = new DataView(out.buffer);
  out.set([0x67, 0x6c, 0x54, 0x46]);
  dv.setUint32(4, 2, true);
  dv.setUint32(8, total, true);
  dv.setUint32(12, jsonLen, true);
  dv.setUint32(16, 0x4e4f534a, true);
  out.fill(0x20, 20, 20 + jsonLen);
  out.set(text, 20);
  if (bin) {
    dv.setUint32(20 + jsonLen, binLen, true);
    dv.setUint32(24 + jsonLen, 0x004e4942, true);
    out.set(bin, 28 + jsonLen);
  }
  return out;
}

/** { json, bin } of a GLB or glTF (embedded buffers only). */
export function unpackGltf(bytes) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (dv.getUint32(0, true) !== 0x46546c67) return { json: JSON.parse(new TextDecoder().decode(bytes)), bin: null };
  const jsonLen = dv.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + jsonLen)));
  const bin = bytes.length > 28 + jsonLen ? bytes.subarray(28 + jsonLen, 28 + jsonLen + dv.getUint32(20 + jsonLen, true)) : null;
  return { json, bin };
}

/** The same file as a GLB without images, textures and materials: three.js in Node can neither
 * decode images nor fetch data URIs (no ProgressEvent). */
export function withoutImages(bytes) {
  let { json, bin } = unpackGltf(bytes);
  for (const key of ['images', 'textures', 'samplers', 'materials']) delete json[key];
  for (const m of json.meshes ?? []) for (const p of m.primitives) delete p.material;
  const uri = json.buffers?.[0]?.uri;
  if (!bin && uri?.startsWith('data:')) {
    bin = new Uint8Array(Buffer.from(uri.slice(uri.indexOf(',') + 1), 'base64'));
    delete json.buffers[0].uri;
  }
  return packGlb(json, bin);
}

/** Loads bytes with three.js's GLTFLoader (as a browser would) → the loader's gltf object. */
export function threeLoad(bytes) {
  const ab = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((resolve, reject) => new GLTFLoader().parse(ab, '', resolve, reject));
}

/** Node index of every joint name the core reports, from the file's own node names. */
export function nodeIndexOfJoints(json, jointNames) {
  return jointNames.map((name) => {
    const m = /^node_(\d+)$/.exec(name);
    const byName = json.nodes.findIndex((n) => n.name === name);
    return byName >= 0 ? byName : m ? Number(m[1]) : -1;
  });
}
