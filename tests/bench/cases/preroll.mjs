// Pre-roll by Poisson shape interpolation on the generated tube (bend 120°, twist 90°): frames
// per second after the one factorisation, at 10k / 50k / 200k triangles, WASM vs native, against
// the linear blending baseline. error = p95 per-face area deviation (against the linear
// interpolation of each face's area) over the in-between frames.
import { createPreroll, makeTube } from '../../../wasm/js/preroll.mjs';

const FRAMES = 20;

export async function run({ core, runNative, timeIt }) {
  const rows = [];
  for (const triangles of [10_000, 50_000, 200_000]) {
    const segments = Math.round(Math.sqrt(triangles / 3));
    const t = makeTube(core, { segments, rings: Math.floor(1.5 * segments), bend: 120, twist: 90 });
    if (!t.ok) throw new Error(t.error);
    const start = performance.now();
    const r = createPreroll(core, { neutral: t.positions, triangles: t.triangles, target: t.target, frames: FRAMES });
    if (!r.ok) throw new Error(r.error);
    const setupMs = performance.now() - start;
    const { preroll } = r;
    const n = preroll.info.triangles;
    const name = `preroll tube ${n} triangles (frames/s; factorisation ${(preroll.info.factorSeconds * 1000).toFixed(0)} ms wasm)`;
    const poisson = preroll.sequence('poisson');
    const linear = preroll.sequence('linear');
    const minMs = triangles > 100_000 ? 2000 : 1000;
    const wasmPoisson = timeIt(() => preroll.throughput('poisson', 1), { minMs }) * (FRAMES + 1);
    const wasmLinear = timeIt(() => preroll.throughput('linear', 1), { minMs }) * (FRAMES + 1);
    const native = runNative('preroll_bench', [String(triangles), String(FRAMES)]);
    rows.push(
      { case: name, impl: 'rigless-wasm poisson', ops_per_s: wasmPoisson, error: poisson.areaP95, setup_ms: setupMs },
      { case: name, impl: 'rigless-native poisson', ops_per_s: native.frames_per_s, error: native.area_p95, factor_s: native.factor_s },
      { case: name, impl: 'rigless-wasm linear blend (baseline)', ops_per_s: wasmLinear, error: linear.areaP95 },
    );
    preroll.dispose();
  }
  return rows;
}
