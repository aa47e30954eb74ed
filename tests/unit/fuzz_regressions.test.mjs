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

  it.each(files)('%s is refused with a clean error', (name) => {
    const r = core.loadAsset(new Uint8Array(readFileSync(join(dir, name))), name);
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(new RegExp(`^${name.replace(/\./g, '\\.')}: \\S`));
    expect(r.error).not.toMatch(/abort|RuntimeError|out of memory|memory access/i);
    expect(core.broken).toBe(false);
    const walk = core.sample('walk'); // the module still works afterwards
    expect(walk.ok).toBe(true);
    expect(walk.asset.info.jointNames.length).toBeGreaterThan(20);
    walk.asset.dispose();
  });
});
