// Every file in tests/fuzz/regressions/ (inputs found by npm run fuzz, and hostile inputs kept on
// purpose) loads as a clean error value: ok false, a message naming the file, the module intact.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';

const dir = join(import.meta.dirname, '..', 'fuzz', 'regressions');
const files = readdirSync(dir).filter((f) => /\.(bvh|obj|glb|gltf)$/.test(f)).sort();

let core;
beforeAll(async () => {
  core = await loadCore();
});

describe('fuzz regressions', () => {
  it('the folder holds inputs for every importer', () => {
    expect(new Set(files.map((f) => f.split('.').pop().replace('glb', 'gltf')))).toEqual(new Set(['bvh', 'obj', 'gltf']));
  });

  it.each(files)('%s is refused with a clean error, or loads and exports cleanly', (name) => {
    const r = core.loadAsset(new Uint8Array(readFileSync(join(dir, name))), name);
    if (r.ok) {
      // accepted (e.g. names that are not UTF-8, which once aborted the GLB writer): every export works
      for (const format of ['glb', 'bvh', 'obj']) {
        const e = r.asset.export(format, r.asset.info.clips.length ? 0 : -1);
        if (format === 'glb') expect(e.ok, e.error).toBe(true);
        if (e.ok) expect(core.loadAsset(e.bytes, `again.${format}`).ok).toBe(true);
        else expect(e.error).toMatch(/\S/);
      }
      r.asset.dispose();
    } else {
      expect(r.error).toMatch(new RegExp(`^${name.replace(/\./g, '\\.')}: \\S`));
      expect(r.error).not.toMatch(/abort|RuntimeError|out of memory|memory access/i);
    }
    expect(core.broken).toBe(false);
    const walk = core.sample('walk'); // the module still works afterwards
    expect(walk.ok).toBe(true);
    expect(walk.asset.info.jointNames.length).toBeGreaterThan(20);
    walk.asset.dispose();
  });
});
