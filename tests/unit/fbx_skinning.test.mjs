// FBX skinning against ufbx's own evaluation (tests/native/fbx_skin_check.cpp, built by
// `make -C wasm native`): the vertices Rigless skins from its imported skeleton, clip and bind
// matrices equal the ones ufbx skins itself, at four frames of every animation stack.
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { dataPath } from './data.mjs';

const tool = new URL('../../wasm/build/native/bin/fbx_skin_check', import.meta.url).pathname;
const files = [
  'fbx/quaternius_Male_Casual.fbx',
  'fbx/ufbx_max2009_cube_anim_6100_ascii.fbx',
  'fbx/ufbx_max_transformed_skin_7500_ascii.fbx',
  'fbx/ufbx_maya_game_sausage_6100_ascii_wiggle.fbx',
  'fbx/ufbx_maya_game_sausage_7500_binary_wiggle.fbx',
].map(dataPath);
const hasFiles = files.every((f) => existsSync(f));
if (!hasFiles) console.warn('\n*** ../shared/data/fbx is incomplete: the FBX skinning check is SKIPPED ***\n');

describe.skipIf(!hasFiles)('FBX skinning = ufbx skinning', () => {
  it('every skinned vertex within 1e-5 m of ufbx where it has at most 4 influences', () => {
    expect(existsSync(tool), `${tool} is missing: make -C wasm native`).toBe(true);
    const r = spawnSync(tool, files, { encoding: 'utf8' });
    expect(r.stderr).toBe('');
    expect(r.status).toBe(0);
    const lines = r.stdout.trim().split('\n');
    expect(lines).toHaveLength(files.length);
    for (const line of lines) {
      const [, file, worst, worstFour, vertices, frames] = line.match(/^(.*): worst (\S+) m \((\S+) m where .*\) over (\d+) vertices x (\d+) frames$/);
      expect(Number(vertices), file).toBeGreaterThan(0);
      expect(Number(frames), file).toBeGreaterThanOrEqual(4);
      expect(Number(worstFour), file).toBeLessThan(1e-5);
      // Male_Casual has 40 vertices with 5+ influences, kept to their 4 strongest: 1.9 cm at worst
      // on a 4.84 m figure; the other files have at most 4.
      expect(Number(worst), file).toBeLessThan(file.includes('Male_Casual') ? 0.025 : 1e-5);
    }
  });
});
