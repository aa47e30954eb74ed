// Input limits (issue 7): one set of numbers in the core (src/core/limits.h), shared by the CLI and
// the page, and files beyond them refused from their header or accessor counts, naming the limit.
import { mkdtempSync, rmSync, truncateSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { makeContext, MAX_INPUT_BYTES } from '../../wasm/js/cli-context.mjs';
import { loadCore } from '../../wasm/js/core.mjs';
import { MAX_HASH_CHARS } from '../../web/app/state.mjs';
import { GltfDoc } from './gltf_fixtures.mjs';

let core, L;
beforeAll(async () => {
  core = await loadCore();
  L = core.limits();
});

const encode = (text) => new TextEncoder().encode(text);
const load = (text, name) => core.loadAsset(typeof text === 'string' ? encode(text) : text, name);

/** A root with `children` child joints side by side (no End Sites), one rotation channel each;
 * zero motion lines when `frames` is small. */
function flatBvh(children, frames, { channels = true } = {}) {
  const ch = channels ? 'CHANNELS 1 Zrotation\n' : '';
  let s = `HIERARCHY\nROOT hips\n{\nOFFSET 0 1 0\n${ch}`;
  for (let i = 0; i < children; ++i) s += `JOINT j${i}\n{\nOFFSET 0 0.1 0\n${ch}}\n`;
  s += `}\nMOTION\nFrames: ${frames}\nFrame Time: 0.0333333\n`;
  const line = '0 '.repeat(children + 1) + '\n';
  return channels && frames <= 10 ? s + line.repeat(frames) : s; // motion lines only for the small ones

}

describe('input limits', () => {
  it('are one set of numbers, used by the CLI and the link decoder', () => {
    expect(L).toEqual({
      fileBytes: 512 * 1024 * 1024, vertices: 1e7, triangles: 2e7, frames: 1e6, joints: 4096,
      clipTransforms: 1e7, accessorElements: 6e7, linkChars: 8192,
    });
    expect(MAX_INPUT_BYTES).toBe(L.fileBytes);
    expect(MAX_HASH_CHARS).toBe(L.linkChars);
  });

  it('refuses a BVH header announcing 10^9 frames, at the header line, with the limit', () => {
    const r = load(flatBvh(1, 1e9), 'long.bvh');
    expect(r.ok).toBe(false);
    expect(r.error).toBe(`long.bvh: line 13: Frames: 1000000000 is over the limit of ${L.frames}`);
  });

  it('refuses frames x joints over the limit before filling a channel-less clip', () => {
    // 21 joints x 10^6 frames = 2.1e7 transforms, and no motion lines needed to allocate them.
    const r = load(flatBvh(20, L.frames, { channels: false }), 'rest.bvh');
    expect(r.ok).toBe(false);
    expect(r.error).toContain(`frames x joints: ${21 * L.frames} is over the limit of ${L.clipTransforms}`);
    // at the limit itself the file is read: 10 joints x 10^6 frames of the rest pose
    const ok = load(flatBvh(9, L.frames, { channels: false }), 'rest.bvh');
    expect(ok.ok).toBe(true);
    expect(ok.asset.info.clips[0].frames).toBe(L.frames);
    ok.asset.dispose();
  });

  it('accepts a skeleton of exactly the joint limit and refuses one more', () => {
    const at = load(flatBvh(L.joints - 1, 1), 'wide.bvh');
    expect(at.ok, at.error).toBe(true);
    expect(at.asset.info.jointNames.length).toBe(L.joints);
    at.asset.dispose();
    const over = load(flatBvh(L.joints, 1), 'wide.bvh');
    expect(over.ok).toBe(false);
    expect(over.error).toMatch(new RegExp(`^wide\\.bvh: line \\d+: joints: ${L.joints + 1} is over the limit of ${L.joints}$`));
  });

  it('refuses a glTF POSITION accessor declaring more vertices than the limit', () => {
    const d = new GltfDoc();
    d.node({ name: 'tri', mesh: 0 });
    d.json.scenes[0].nodes = [0];
    const pos = d.accessor(new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]), 'VEC3', { count: 1e9 });
    d.json.meshes = [{ primitives: [{ attributes: { POSITION: pos } }] }];
    const r = load(d.glb(), 'huge.glb');
    expect(r.ok).toBe(false);
    expect(r.error).toContain(`POSITION: vertices: 1000000000 is over the limit of ${L.vertices}`);
  });

  it('refuses any glTF accessor longer than the element limit, naming it', () => {
    const d = new GltfDoc();
    d.node({ name: 'hip' });
    d.json.scenes[0].nodes = [0];
    const input = d.accessor(new Float32Array([0, 1]), 'SCALAR', { count: L.accessorElements + 1, min: [0], max: [1] });
    const output = d.accessor(new Float32Array([0, 0, 0, 0, 1, 0]), 'VEC3');
    d.json.animations = [{ channels: [{ sampler: 0, target: { node: 0, path: 'translation' } }], samplers: [{ input, output }] }];
    const r = load(d.glb(), 'keys.glb');
    expect(r.ok).toBe(false);
    expect(r.error).toContain(`accessor ${input}: count ${L.accessorElements + 1} is too large (the limit is ${L.accessorElements} elements)`);
  });

  it('refuses OBJ vertex and triangle counts over the limits as the lines are read', () => {
    // Checked per line, so the message names the first line beyond the limit; a limit-sized file
    // is too large for a unit test, so the polygon case uses one face of limit + 3 corners.
    const text = 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf ' + '1 2 3 '.repeat(Math.ceil((L.triangles + 3) / 3)) + '\n';
    const r = load(text, 'fan.obj');
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(new RegExp(`^fan\\.obj: line 4: triangles: \\d+ is over the limit of ${L.triangles}$`));
  });

  it('the CLI refuses an input file over the byte limit without reading it', () => {
    const dir = mkdtempSync(join(tmpdir(), 'rigless-limits-'));
    try {
      const big = join(dir, 'big.glb');
      writeFileSync(big, '');
      truncateSync(big, L.fileBytes + 1); // sparse: no disk used
      const ctx = makeContext(core);
      expect(() => ctx.readInput(big)).toThrow(`${big}: ${L.fileBytes + 1} bytes is over the ${L.fileBytes}-byte limit`);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });
});
