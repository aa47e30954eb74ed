// IK solves per second on identical chains and targets: our FABRIK in WASM (its chain fast path,
// positions only or with the pose, and its tree path ('general', chainPath: false), in one call
// for all targets and through the JS API one call per solve), our
// native build, and the JS peers three-ik (FABRIK), @aminere/fullik (FABRIK, a Caliko port) and
// three.js's CCDIKSolver. Like with like: every solver starts each target from the straight rest
// chain (root fixed at the origin, bones along +Z, no joint limits: none of the peers is given
// constraints), stops at the same tolerance or iteration limit, and reports its mean iterations
// and final error, measured from its own output (positions, or the FK of its pose). The timed
// loop does only the work a caller needs per target (reset to the start pose, solve); counting
// iterations and measuring the error happen in a separate, untimed pass over the same targets.
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import * as THREE from 'three';
import { CCDIKSolver } from 'three/examples/jsm/animation/CCDIKSolver.js';
import { createIk } from '../../../wasm/js/ik.mjs';

const TOLERANCE = 1e-3;
const MAX_ITERATIONS = 64;
const TARGETS = 500;
const CHAINS = [
  { joints: 3, bone: 0.45 },
  { joints: 10, bone: 0.1 },
];

const peersDir = fileURLToPath(new URL('../peers/', import.meta.url));

// The peers live in a package folder of their own (three-ik needs three 0.112).
function requirePeers() {
  if (!existsSync(`${peersDir}node_modules/three-ik`) || !existsSync(`${peersDir}node_modules/@aminere/fullik`))
    execFileSync('npm', ['install', '--no-audit', '--no-fund'], { cwd: peersDir, stdio: 'inherit' });
  const require = createRequire(`${peersDir}package.json`);
  return { OLD_THREE: require('three'), threeIk: require('three-ik'), FIK: require('@aminere/fullik') };
}

// Deterministic targets uniformly in the shell 0.15..0.8 of the chain's reach (mulberry32).
function targets(reach, count, seed) {
  let a = seed >>> 0;
  const rand = () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = Math.imul(a ^ (a >>> 15), a | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  const out = new Float32Array(count * 3);
  for (let i = 0; i < count; ) {
    const v = [rand() * 2 - 1, rand() * 2 - 1, rand() * 2 - 1];
    const n = Math.hypot(...v);
    if (n < 1e-3 || n > 1) continue;
    const r = reach * (0.15 + 0.65 * Math.cbrt(rand()));
    out.set(v.map((x) => (x / n) * r), i * 3);
    i++;
  }
  return out;
}

/** A chain of THREE.Bone (any three version) along +Z, in a scene with a target object. */
function boneChain(T, joints, bone) {
  const scene = new T.Scene();
  const bones = [];
  for (let j = 0; j < joints; j++) {
    const b = new T.Bone();
    if (j > 0) {
      b.position.set(0, 0, bone);
      bones[j - 1].add(b);
    } else scene.add(b);
    bones.push(b);
  }
  const target = new T.Bone();
  scene.add(target);
  const reset = (x, y, z) => {
    for (const b of bones) b.quaternion.set(0, 0, 0, 1);
    target.position.set(x, y, z);
    scene.updateMatrixWorld(true);
  };
  const p = new T.Vector3();
  const error = () => {
    bones[joints - 1].updateMatrixWorld(true);
    p.setFromMatrixPosition(bones[joints - 1].matrixWorld);
    return p.distanceTo(target.position);
  };
  return { scene, bones, target, reset, error };
}

// Each solver: solve(x, y, z) is the timed work; stats() gives the last solve's iterations and error.
function threeIkSolver({ OLD_THREE, threeIk }, joints, bone) {
  const c = boneChain(OLD_THREE, joints, bone);
  c.reset(0, 0, 1);
  const ik = new threeIk.IK();
  const chain = new threeIk.IKChain();
  c.bones.forEach((b, j) => chain.add(new threeIk.IKJoint(b), j === joints - 1 ? { target: c.target } : {}));
  ik.add(chain);
  let it = 0;
  return {
    solve(x, y, z) {
      c.reset(x, y, z);
      it = 0;
      // IK.solve() is one FABRIK iteration (three-ik fixes it so): loop to the shared tolerance.
      while (it < MAX_ITERATIONS && chain._getDistanceFromTarget() > TOLERANCE) {
        ik.solve();
        it++;
      }
    },
    stats: () => ({ iterations: it, error: c.error() }),
  };
}

function fullikSolver({ FIK }, joints, bone) {
  const chain = new FIK.Chain3D();
  chain.addBone(new FIK.Bone3D(new FIK.V3(0, 0, 0), new FIK.V3(0, 0, bone)));
  for (let j = 2; j < joints; j++) chain.addConsecutiveBone(new FIK.V3(0, 0, 1), bone);
  chain.solveDistanceThreshold = TOLERANCE;
  chain.maxIteration = MAX_ITERATIONS;
  chain.minIterationChange = 0; // its default (0.01 units) would stop long before the tolerance
  const rest = chain.cloneBones();
  let it = 0;
  const solveIK = chain.solveIK;
  const counting = function (t) {
    it++;
    return solveIK.call(this, t);
  };
  const target = new FIK.V3();
  const solve = (x, y, z) => {
    // Back to the rest chain in place (solveForTarget replaces chain.bones by clones of the same shape).
    for (let i = 0; i < rest.length; i++) {
      const b = chain.bones[i], r = rest[i];
      b.start.copy(r.start);
      b.end.copy(r.end);
      b.length = r.length;
    }
    target.set(x, y, z);
    chain.solveForTarget(target);
  };
  return {
    solve,
    stats(x, y, z) { // solves again with an iteration counter, which the timed loop does not carry
      chain.solveIK = counting;
      it = 0;
      chain.lastTargetLocation.set(Infinity, Infinity, Infinity); // else it skips a repeated target
      solve(x, y, z);
      chain.solveIK = solveIK;
      return { iterations: it, error: chain.bones[chain.numBones - 1].end.distanceTo(target) };
    },
  };
}

function ccdSolver(joints, bone) {
  const c = boneChain(THREE, joints, bone);
  c.reset(0, 0, 1);
  const links = [];
  for (let j = joints - 2; j >= 0; j--) links.push({ index: j });
  const ik = { target: joints, effector: joints - 1, links, iteration: 1 };
  const solver = new CCDIKSolver({ skeleton: { bones: [...c.bones, c.target] } }, [ik]);
  let it = 0;
  return {
    solve(x, y, z) {
      c.reset(x, y, z);
      it = 0;
      while (it < MAX_ITERATIONS && c.error() > TOLERANCE) {
        solver.updateOne(ik);
        it++;
      }
    },
    stats: () => ({ iterations: it, error: c.error() }),
  };
}

// Our prepared chain through the JS API, one call per solve; with `pose`, each solve also recovers
// the pose (local rotations) and its error is measured on the FK of that pose.
function chainSolver(ik, pose) {
  let last = null;
  return {
    solve(x, y, z) {
      ik.solveChain(x, y, z);
      if (pose) last = ik.chainPose();
    },
    stats: () => {
      const r = ik.chainResult;
      return { iterations: r.iterations, error: pose ? last.residual : r.residual };
    },
  };
}

// Our solver's full solve through the JS API (effectors as objects, results as new typed arrays).
function generalSolver(ik, joints, options) {
  let last = null;
  return {
    solve(x, y, z) {
      last = ik.solve({ effectors: [{ joint: joints - 1, target: [x, y, z] }], ...options });
    },
    stats: () => ({ iterations: last.iterations, error: last.residuals[0] }),
  };
}

// The machine is shared: every implementation, ours and the peers alike, is timed in ROUNDS runs
// of ROUND_MS and keeps its fastest, so a burst of other work does not decide a ratio.
const ROUNDS = 3;
const ROUND_MS = 400;
const fastest = (rate) => Math.max(...Array.from({ length: ROUNDS }, rate));

// Mean iterations and error of a per-solve solver over all targets (untimed), then its speed on the same set.
function measureJs(solver, t, timeIt) {
  let iterations = 0, error = 0, worst = 0;
  const n = t.length / 3;
  for (let i = 0; i < n; i++) {
    solver.solve(t[3 * i], t[3 * i + 1], t[3 * i + 2]);
    const r = solver.stats(t[3 * i], t[3 * i + 1], t[3 * i + 2]);
    iterations += r.iterations;
    error += r.error;
    worst = Math.max(worst, r.error);
  }
  const ops = fastest(() => timeIt(() => {
    for (let i = 0; i < n; i++) solver.solve(t[3 * i], t[3 * i + 1], t[3 * i + 2]);
  }, { minMs: ROUND_MS })) * n;
  return { ops_per_s: ops, error: error / n, max_error: worst, iterations: iterations / n };
}

// A batch call of ours: fn(targets) → { iterations, meanResidual, maxResidual }.
function measureBatch(fn, t, timeIt) {
  const stats = fn(t);
  if (!stats.ok) throw new Error(stats.error);
  const ops = fastest(() => timeIt(() => fn(t), { minMs: ROUND_MS })) * (t.length / 3);
  return { ops_per_s: ops, error: stats.meanResidual, max_error: stats.maxResidual, iterations: stats.iterations };
}

function measureNative(nativeBin, solver, joints, bone, t) {
  const runs = Array.from({ length: ROUNDS }, () => JSON.parse(execFileSync(nativeBin('ik_bench'),
    [solver, String(joints), String(bone), String(TOLERANCE), String(MAX_ITERATIONS), String(ROUND_MS)],
    { input: Array.from(t).join(' '), encoding: 'utf8' })));
  const r = runs[0];
  return { ops_per_s: Math.max(...runs.map((x) => x.solves_per_s)), error: r.mean_error, max_error: r.max_error, iterations: r.iterations };
}

export async function run({ core, nativeBin, timeIt }) {
  const peers = requirePeers();
  const rows = [];
  for (const { joints, bone } of CHAINS) {
    const reach = bone * (joints - 1);
    const t = targets(reach, TARGETS, joints);
    const name = `ik ${joints}-joint chain (${TARGETS} targets, tol ${TOLERANCE} m)`;
    const row = (impl, m) => rows.push({ case: name, impl, ...m });

    const names = Array.from({ length: joints }, (_, j) => `j${j}`);
    const parents = names.map((_, j) => j - 1);
    const restLocal = new Float32Array(joints * 10);
    for (let j = 0; j < joints; j++) restLocal.set([0, 0, j ? bone : 0, 0, 0, 0, 1, 1, 1, 1], j * 10);
    const made = createIk(core, { names, parents, restLocal });
    if (!made.ok) throw new Error(made.error);
    const { ik } = made;
    const options = { tolerance: TOLERANCE, maxIterations: MAX_ITERATIONS };
    const prepared = ik.prepareChain(joints - 1, options);
    if (!prepared.ok) throw new Error(prepared.error);
    row('rigless-wasm chain (one call for all targets)', measureBatch((x) => ik.solveChainMany(x), t, timeIt));
    row('rigless-wasm chain (one JS call per solve)', measureJs(chainSolver(ik, false), t, timeIt));
    row('rigless-wasm chain + pose (one JS call per solve)', measureJs(chainSolver(ik, true), t, timeIt));
    const tree = { ...options, chainPath: false }; // the path for trees, limits and orientations
    row('rigless-wasm general (one call for all targets)', measureBatch((x) => ik.solveMany(joints - 1, x, tree), t, timeIt));
    row('rigless-wasm general (JS API solve() per target)', measureJs(generalSolver(ik, joints, tree), t, timeIt));
    ik.dispose();

    if (existsSync(nativeBin('ik_bench'))) {
      row('rigless-native chain', measureNative(nativeBin, 'chain', joints, bone, t));
      row('rigless-native chain + pose', measureNative(nativeBin, 'chain-pose', joints, bone, t));
      row('rigless-native general', measureNative(nativeBin, 'general', joints, bone, t));
    } else console.warn(`*** ${nativeBin('ik_bench')} is missing (make -C wasm native): no native IK rows ***`);
    row('three-ik 0.1.0 (three 0.112)', measureJs(threeIkSolver(peers, joints, bone), t, timeIt));
    row('@aminere/fullik 1.3.3', measureJs(fullikSolver(peers, joints, bone), t, timeIt));
    row(`three ${THREE.REVISION} CCDIKSolver`, measureJs(ccdSolver(joints, bone), t, timeIt));
  }
  return rows;
}
