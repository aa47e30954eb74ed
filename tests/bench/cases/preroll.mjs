// Pre-roll by Poisson shape interpolation on the generated tube (bend 120°, twist 90°): frames
// per second after the one factorisation, at 10k / 50k / 200k triangles, WASM vs native, against
// a reference implementation of the same method (tests/native/preroll_reference_bench.cpp: the
// paper's method written the textbook way with Eigen sparse matrices, native) and the linear
// blending baseline. Ours runs twice: with the defaults (consistent paths, volume kept, automatic
// alignment) and with the reference's options (shortest arcs, free volume, no alignment), so
// speed and error compare like with like. error = p95 per-face area deviation (against the linear
// interpolation of each face's area) over the in-between frames. Each size also prints the
// factorisation and per-frame times; issue 5's target: <= 20 ms per frame at 50k triangles in
// WASM after a factorisation of <= 2 s.
import { createPreroll, makeTube } from '../../../wasm/js/preroll.mjs';

const FRAMES = 20;
const PAPER = { path: 'shortest', volume: 'free', align: 'none', intermediates: 'none' };

/** Prepares the tube's pre-roll in WASM with `options`; → { preroll, setupMs }. */
function prepare(core, t, options) {
  const start = performance.now();
  const r = createPreroll(core, { neutral: t.positions, triangles: t.triangles, target: t.target, frames: FRAMES, ...options });
  if (!r.ok) throw new Error(r.error);
  return { preroll: r.preroll, setupMs: performance.now() - start };
}

export async function run({ core, runNative, timeIt }) {
  const rows = [];
  for (const triangles of [10_000, 50_000, 200_000]) {
    const segments = Math.round(Math.sqrt(triangles / 3));
    const t = makeTube(core, { segments, rings: Math.floor(1.5 * segments), bend: 120, twist: 90 });
    if (!t.ok) throw new Error(t.error);
    const minMs = triangles > 100_000 ? 2000 : 1000;
    const wasm = (options) => {
      const { preroll, setupMs } = prepare(core, t, options);
      const m = {
        n: preroll.info.triangles,
        factor_s: preroll.info.factorSeconds,
        setup_ms: setupMs,
        poisson: timeIt(() => preroll.throughput('poisson', 1), { minMs }) * (FRAMES + 1),
        poissonP95: preroll.sequence('poisson').areaP95,
      };
      if (!options) {
        m.linear = timeIt(() => preroll.throughput('linear', 1), { minMs }) * (FRAMES + 1);
        m.linearP95 = preroll.sequence('linear').areaP95;
      }
      preroll.dispose();
      return m;
    };
    const ours = wasm();
    const paper = wasm(PAPER);
    const native = runNative('preroll_bench', [String(triangles), String(FRAMES)]);
    const reference = runNative('preroll_reference_bench', [String(triangles), String(FRAMES)]);
    if (reference.triangles !== ours.n) throw new Error(`preroll: the reference tube has ${reference.triangles} triangles, ours ${ours.n}`);
    if (!(reference.endpoint_error < 1e-5)) throw new Error(`preroll: the reference misses the target by ${reference.endpoint_error} of the diagonal`);

    const name = `preroll tube ${ours.n} triangles (frames/s)`;
    const ms = (fps) => (1000 / fps).toFixed(1);
    console.log(`${name}: factorisation WASM ${(ours.factor_s * 1000).toFixed(0)} ms (setup ${ours.setup_ms.toFixed(0)} ms; ` +
      `reference options ${(paper.factor_s * 1000).toFixed(0)} ms), native ${(native.factor_s * 1000).toFixed(0)} ms, ` +
      `reference ${(reference.factor_s * 1000).toFixed(0)} ms; per frame WASM ${ms(ours.poisson)} ms (reference options ${ms(paper.poisson)} ms), ` +
      `native ${ms(native.frames_per_s)} ms, reference ${ms(reference.frames_per_s)} ms` +
      (triangles === 50_000 ? ` (target <= 20 ms per frame WASM after <= 2 s)` : ''));
    rows.push(
      { case: name, impl: 'rigless-wasm poisson', ops_per_s: ours.poisson, error: ours.poissonP95, factor_s: ours.factor_s, setup_ms: ours.setup_ms },
      { case: name, impl: 'rigless-native poisson', ops_per_s: native.frames_per_s, error: native.area_p95, factor_s: native.factor_s },
      { case: name, impl: 'rigless-wasm poisson, reference options', ops_per_s: paper.poisson, error: paper.poissonP95, factor_s: paper.factor_s, setup_ms: paper.setup_ms },
      { case: name, impl: 'reference poisson (Eigen, native)', ops_per_s: reference.frames_per_s, error: reference.area_p95, factor_s: reference.factor_s },
      { case: name, impl: 'rigless-wasm linear blend (baseline)', ops_per_s: ours.linear, error: ours.linearP95 },
    );
  }
  return rows;
}
