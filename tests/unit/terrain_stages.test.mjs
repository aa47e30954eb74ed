// The foot stages of the terrain adaptation, each against the invariant it keeps
// (tests/native/terrain_stages_test.cpp, built by `make -C wasm native`): contact phases and
// locks, the carried displacement, the foot plane fit, the shift off a step edge, the rigid fit
// along the ground and no sliding of a locked point.
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { describe, expect, it } from 'vitest';

const tool = new URL('../../wasm/build/native/bin/terrain_stages_test', import.meta.url).pathname;

describe('terrain foot stages (native)', () => {
  it('every stage keeps its invariant', () => {
    expect(existsSync(tool), `${tool} is missing: make -C wasm native`).toBe(true);
    const r = spawnSync(tool, [], { encoding: 'utf8' });
    const lines = r.stdout.trim().split('\n');
    console.log(lines.at(-1));
    expect(lines.filter((l) => l.startsWith('FAIL'))).toEqual([]);
    expect(r.status).toBe(0);
    expect(lines.at(-1)).toMatch(/^terrain_stages_test: ok \d+ checks$/);
  });
});
