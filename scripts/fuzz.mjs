#!/usr/bin/env node
// npm run fuzz: builds the libFuzzer harnesses (make -C wasm fuzz) and runs each for a bounded
// time, seeded from small files the core generates (samples exported as BVH / OBJ / GLB, plus a
// few hand-written edge cases) and, read-only, /work/shared/data when present.
//   node scripts/fuzz.mjs [--seconds N] [--no-build] [bvh obj glb fbx usd]   (default 60 s each; FUZZ_SECONDS too)
// A crash or hang stops with exit 1 and leaves the input in wasm/build/fuzz/artifacts/: copy it
// into tests/fuzz/regressions/ (with the format's extension) so tests/unit/fuzz_regressions.test.mjs
// keeps it fixed.
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readdirSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { loadCore } from '../wasm/js/core.mjs';
import { usdaOfAsset } from '../wasm/js/usd.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const at = args.indexOf('--seconds');
const seconds = Number(at >= 0 ? args.splice(at, 2)[1] : process.env.FUZZ_SECONDS ?? 60);
const targets = args.filter((a) => !a.startsWith('--')).length ? args.filter((a) => !a.startsWith('--')) : ['bvh', 'obj', 'glb', 'fbx', 'usd'];
const build = join(root, 'wasm', 'build', 'fuzz');
const shared = '/work/shared/data';

if (!args.includes('--no-build')) {
  execFileSync('node', [join(root, 'scripts', 'setup.mjs'), '--no-browser', '--fuzz'], { stdio: 'inherit' });
  execFileSync('make', ['-s', '-j2', '-C', join(root, 'wasm'), 'fuzz', 'wasm'], { stdio: 'inherit' }); // wasm: for the seeds
}

/** Seed files per harness, written fresh into build/fuzz/seeds/<target>. */
async function writeSeeds() {
  const core = await loadCore();
  const seeds = { bvh: {}, obj: {}, glb: {}, fbx: {}, usd: {} };
  for (const name of core.sampleNames()) {
    const r = core.sample(name);
    if (!r.ok) continue;
    for (const format of ['bvh', 'obj', 'glb']) {
      const e = r.asset.export(format, r.asset.info.clips.length ? 0 : -1);
      if (e.ok && e.bytes.length <= 1 << 20) seeds[format][`${name}.${format}`] = e.bytes;
    }
    const u = usdaOfAsset(r.asset, 0);
    if (u.ok && u.bytes.length <= 1 << 20) seeds.usd[`${name}.usda`] = u.bytes;
    r.asset.dispose();
  }
  Object.assign(seeds.bvh, {
    'tiny.bvh': 'HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\nJOINT b { OFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.033333\n0 0 0 0 0 0 10 20 30\n1 0 0 90 0 0 -10 0 5\n',
    'empty-motion.bvh': 'HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 0\nFrame Time: 1\n',
  });
  Object.assign(seeds.obj, {
    'quad.obj': 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\ng quad\nf 1/1/1 2/2/1 3/3/1 4/4/1\no neg\nf -1 -2 -3\n',
  });
  Object.assign(seeds.glb, {
    'minimal.gltf': '{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"name":"n","children":[1]},{"translation":[0,1,0]}]}',
  });
  Object.assign(seeds.fbx, {
    'bone.fbx': '; FBX 7.4.0 project file\nFBXHeaderExtension: {\n FBXVersion: 7400\n}\nObjects: {\n Model: 1, "Model::a", "LimbNode" {\n  Properties70: {\n   P: "Lcl Translation", "Lcl Translation", "", "A",0,1,0\n  }\n }\n}\nConnections: {\n C: "OO",1,0\n}\n',
  });
  Object.assign(seeds.usd, {
    'ref.usda': '#usda 1.0\n(\n    subLayers = [@./missing.usda@]\n)\ndef Xform "A" (prepend references = @./b.usda@</B>)\n{\n    double3 xformOp:translate.timeSamples = {1: (0, 1, 0), 2: (1, 0, 0)}\n    uniform token[] xformOpOrder = ["xformOp:translate"]\n    def Mesh "M" { int[] faceVertexCounts = [3]\n int[] faceVertexIndices = [0, 1, 2]\n point3f[] points = [(0, 0, 0), (1, 0, 0), (0, 1, 0)] }\n}\n',
  });
  const dirs = {};
  for (const [target, files] of Object.entries(seeds)) {
    dirs[target] = join(build, 'seeds', target);
    mkdirSync(dirs[target], { recursive: true });
    for (const [name, bytes] of Object.entries(files)) writeFileSync(join(dirs[target], name), bytes);
  }
  return dirs;
}

/** Shared real files of the target's formats, when present (read in place, never copied). */
function sharedDirs(target) {
  if (!existsSync(shared)) return [];
  const want = { bvh: ['.bvh'], obj: ['.obj'], glb: ['.glb', '.gltf'], fbx: ['.fbx'], usd: ['.usd', '.usda', '.usdc', '.usdz'] }[target];
  const found = new Set();
  const walk = (dir) => {
    for (const e of readdirSync(dir)) {
      const p = join(dir, e);
      if (statSync(p).isDirectory()) walk(p);
      else if (want.some((x) => e.toLowerCase().endsWith(x))) found.add(dir);
    }
  };
  walk(shared);
  return [...found];
}

const seedDirs = await writeSeeds();
let failed = 0;
for (const target of targets) {
  const corpus = join(build, 'corpus', target); // new inputs go here (first directory)
  const artifacts = join(build, 'artifacts');
  mkdirSync(corpus, { recursive: true });
  mkdirSync(artifacts, { recursive: true });
  const extra = sharedDirs(target);
  process.stderr.write(`fuzz ${target}: ${seconds} s, seeds ${seedDirs[target]}${extra.length ? ` + ${extra.length} shared dir(s)` : ''}\n`);
  const r = spawnSync(
    join(build, 'bin', `fuzz_${target}`),
    [`-max_total_time=${seconds}`, '-timeout=10', '-rss_limit_mb=2048', '-max_len=262144', '-print_final_stats=1',
      `-artifact_prefix=${artifacts}/${target}-`, corpus, seedDirs[target], ...extra],
    { stdio: ['ignore', 'inherit', 'pipe'], encoding: 'utf8', maxBuffer: 1 << 28 },
  );
  const log = r.stderr ?? '';
  const stats = log.split('\n').filter((l) => /stat::number_of_executed_units|stat::peak_rss_mb|cov: /.test(l)).slice(-3);
  if (r.status !== 0) {
    ++failed;
    process.stderr.write(log.split('\n').slice(-60).join('\n') + `\nfuzz ${target}: FAILED (exit ${r.status}); input saved under ${artifacts}\n`);
  } else {
    process.stderr.write(`fuzz ${target}: ok\n  ${stats.join('\n  ')}\n`);
  }
}
process.exit(failed ? 1 : 0);
