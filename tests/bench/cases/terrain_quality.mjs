// Terrain adaptation quality against the input, per clip: the identity invariant (the clip
// adapted onto flat ground at its own floor, read back through three.js) and, over the five
// generated grounds, crouch and knee flexion (input -> output). Printed as its own table; no
// speed rows.
import { readFileSync } from 'node:fs';
import { adaptOverGrounds } from '../../unit/terrain_grounds.mjs';
import { identityFigures } from '../../unit/terrain_measures.mjs';

const files = ['mocap/cmu_02_01_walk.bvh', 'mocap/cmu_131_01_start_walk_stop.bvh', 'mocap/cmu_49_04_run_leap.bvh'];

export async function run({ core, hasData, dataPath }) {
  const clips = [['sample:walk', () => core.sample('walk').asset]];
  if (hasData) for (const f of files) clips.push([f, () => core.loadAsset(new Uint8Array(readFileSync(dataPath(f))), f).asset]);
  const cm = (m) => (100 * m).toFixed(2);
  console.log('\nterrain quality against the input (identity: flat ground at the file floor; cm, degrees)');
  for (const [name, load] of clips) {
    const asset = load();
    const id = await identityFigures(core, asset);
    if (!id.skipped)
      console.log(`  ${name} identity: joints ${cm(id.joint)}, feet ${cm(id.foot)}, hips median ${cm(id.hip)}, knee flexion median change ${id.knee.toFixed(2)}`);
    for (const [ground, r] of Object.entries(adaptOverGrounds(core, asset))) {
      const m = r.report.metrics;
      console.log(`  ${name} ${ground}: crouch median ${cm(m.crouchMedian)} p95 ${cm(m.crouchP95)}; knee flexion median ` +
        `${m.kneeFlexionInputMedian.toFixed(0)} -> ${m.kneeFlexionOutputMedian.toFixed(0)}, max ${m.kneeFlexionInputMax.toFixed(0)} -> ` +
        `${m.kneeFlexionOutputMax.toFixed(0)}; drift ${(1000 * m.maxDrift).toFixed(1)} mm, sink ${(1000 * m.maxSink).toFixed(1)} mm`);
      r.asset.dispose();
      r.ground.dispose();
    }
    asset.dispose();
  }
  return [];
}
