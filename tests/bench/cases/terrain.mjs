// Terrain adaptation throughput (adapted frames per second) of one CMU walk over stairs: our
// WASM core against our native build of the same sources. error = the worst horizontal foot
// drift over a contact (m), one of the quality figures, from the same run.
import { readFileSync } from 'node:fs';
import { adapt, groundFromPreset, placePreset } from '../../../wasm/js/terrain.mjs';

const file = 'mocap/cmu_02_01_walk.bvh';

export async function run({ core, hasData, dataPath, runNative, timeIt }) {
  if (!hasData) return [];
  const r = core.loadAsset(new Uint8Array(readFileSync(dataPath(file))), file);
  if (!r.ok) throw new Error(r.error);
  const { asset } = r;
  const frames = asset.info.clips[0].frames;
  const placed = placePreset(core, asset, { kind: 'stairs', riser: 0.17, tread: 0.3, count: 10 }, { ahead: 1 });
  if (!placed.ok) throw new Error(placed.error);
  const { ground } = groundFromPreset(core, placed.preset);
  let drift = 0;
  const once = () => {
    const a = adapt(core, asset, ground);
    if (!a.ok) throw new Error(a.error);
    drift = a.report.metrics.maxDrift;
    a.asset.dispose();
  };
  const wasm = timeIt(once, { minMs: 2000 }) * frames;
  const native = runNative('terrain_bench', [dataPath(file), 'stairs-up', '2000']);
  ground.dispose();
  asset.dispose();
  const name = `terrain adapt ${file.split('/').pop()} over stairs (${frames} frames)`;
  return [
    { case: name, impl: 'rigless-wasm', ops_per_s: wasm, error: drift },
    { case: name, impl: 'rigless-native', ops_per_s: native.frames_per_s, error: native.max_drift },
  ];
}
