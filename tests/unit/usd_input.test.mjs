// USD is written, not read: a stage given as input (our own export) is refused with one line
// that says so and names the formats that are read, in the core and in the CLI.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';

const cli = new URL('../../wasm/js/cli.mjs', import.meta.url).pathname;
const rigless = (...args) => spawnSync(process.execPath, [cli, ...args], { encoding: 'utf8' });
const tmp = mkdtempSync(join(tmpdir(), 'rigless-usd-input-'));

describe('a USD stage as input', () => {
  it('is refused naming what is read instead', async () => {
    const stage = join(tmp, 'walk.usda');
    expect(rigless('convert', 'sample:walk', stage).status).toBe(0);
    const core = await loadCore();
    for (const name of ['walk.usda', 'walk.USDC', 'walk.usdz']) {
      const r = core.loadAsset(new Uint8Array(readFileSync(stage)), name);
      expect(r.ok).toBe(false);
      expect(r.error).toBe(`${name}: USD is written (--out OUT.usda), not read yet: bring the stage in as GLB, FBX or BVH`);
    }
    const info = rigless('info', stage);
    expect(info.status).toBe(2);
    expect(info.stderr).toMatch(/walk\.usda: USD is written \(--out OUT\.usda\), not read yet/);
  });
});
