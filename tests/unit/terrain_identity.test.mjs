// The identity invariant of the terrain adaptation: a clip adapted onto level flat ground at its
// file's own floor (y = 0) comes back as it went in, but for the capture floor's tilt. Input and
// output are both written as GLB by the core and read back by three.js (its own glTF reader,
// animation sampling and forward kinematics), so the core's FK does not check itself.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { bvhFiles, gltfFiles, hasData, readData } from './data.mjs';
import { identityFigures } from './terrain_measures.mjs';

// The invariant's targets (issue 13): every joint within 2.5 cm, feet within 1.5 cm, median knee
// flexion within 3 degrees, hips within 1 cm (median).
const TARGET = { joint: 0.025, foot: 0.015, knee: 3, hip: 0.01 };
// Clips that do not meet every target yet, held to what they reach so they get no worse. What
// is left is mostly height: the toe tips 2-3.5 cm low as they come down (CMU clips, whose toe
// end sites the toe bend puts on their clearance while the input still lowers them), and the
// heel low as it rises off its lock. CMU 131_01 also slides 4.5 cm inside one slow stretch of
// its heel (frames 829-928), which the lock takes out. CesiumMan's knee median is 3.38° (3.3°
// before the locks glided with the input).
const KNOWN_GAPS = {
  'sample:walk': { joint: 0.026, foot: 0.02 },
  'mocap/cmu_02_01_walk.bvh': { joint: 0.063, foot: 0.039 },
  'mocap/cmu_131_01_start_walk_stop.bvh': { joint: 0.097, foot: 0.067 },
  'mocap/cmu_49_04_run_leap.bvh': { joint: 0.038, foot: 0.027 },
  'gltf/CesiumMan.glb': { joint: 0.046, foot: 0.025, knee: 3.4 },
};

const clips = [...bvhFiles, ...gltfFiles];

describe('terrain identity: a clip adapted onto its own flat floor comes back unchanged', () => {
  let core;
  beforeAll(async () => {
    core = await loadCore();
  });

  it('the built-in walk', async () => {
    const walk = core.sample('walk').asset;
    const fig = await identityFigures(core, walk);
    walk.dispose();
    console.log(`identity sample:walk ${show(fig)}`);
    expectIdentity(fig, 'sample:walk');
  });

  it.skipIf(!hasData).each(clips)('%s', async (file) => {
    const loaded = core.loadAsset(readData(file), file);
    expect(loaded.ok).toBe(true);
    const fig = await identityFigures(core, loaded.asset);
    loaded.asset.dispose();
    if (fig.skipped) {
      console.log(`identity ${file}: not adaptable (${fig.skipped})`);
      return;
    }
    console.log(`identity ${file} ${show(fig)}`);
    expectIdentity(fig, file);
  });
});

function show(f) {
  const cm = (m) => (100 * m).toFixed(2);
  return `joints ${cm(f.joint)} cm, feet ${cm(f.foot)} cm (height ${cm(f.footHeight)} cm), hips (median) ${cm(f.hip)} cm, knee flexion (median) ${f.knee.toFixed(2)}°, floor ${f.floor.level} tilt ${(100 * f.floor.slopeX).toFixed(2)}%/${(100 * f.floor.slopeZ).toFixed(2)}%`;
}

function expectIdentity(f, clip) {
  const limit = { ...TARGET, ...KNOWN_GAPS[clip] };
  for (const k of Object.keys(TARGET)) expect(f[k], `${clip}: ${k}`).toBeLessThanOrEqual(limit[k]);
  // Heights: the floor is the file's own, so no foot is put into the ground or lifted off it by
  // more than the contact locks' clearance rule moves it (6 cm at most, CMU 131_01's curled toes).
  expect(f.footHeight).toBeLessThanOrEqual(0.06);
}
