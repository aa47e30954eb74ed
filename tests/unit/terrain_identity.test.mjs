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
// is left is the feet rolling off the ball: a point that comes down while another holds the foot
// is locked where the rigid foot puts it, while the capture slides it on (CMU 02_01's ball moves
// 5 cm forward as its heel rises).
const KNOWN_GAPS = {
  'sample:walk': { joint: 0.033, foot: 0.033 },
  'mocap/cmu_02_01_walk.bvh': { joint: 0.075, foot: 0.054 },
  'mocap/cmu_02_03_run_jog_daz.bvh': { foot: 0.022 },
  'mocap/cmu_131_01_start_walk_stop.bvh': { joint: 0.097, foot: 0.078 },
  'mocap/cmu_49_04_run_leap.bvh': { joint: 0.047, foot: 0.032 },
  'gltf/CesiumMan.glb': { joint: 0.049, foot: 0.04, knee: 3.35 },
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
