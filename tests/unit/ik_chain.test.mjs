// The FABRIK chain fast path (wasm/src/ik/fabrik_chain.h, IkSolver.prepareChain): the same results as the
// tree path (solve() with chainPath: false) bit for bit (positions, pose, residual, iterations, restarts) on chains, on a
// branch of a tree with a twisted, scaled start pose, with stretch limits, out of reach and in
// deadlock; determinism; the batch call; views that survive a memory growth; bad input.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { createIk } from '../../wasm/js/ik.mjs';
import { chain, fk, norm, qaxis, qmul, random, randomInShell, sub, transformAt } from './ik_helpers.mjs';

let core;
beforeAll(async () => {
  core = await loadCore();
});

const make = (skeleton) => {
  const r = createIk(core, skeleton);
  expect(r.error).toBeUndefined();
  return r.ik;
};
const prepare = (ik, joint, options) => {
  const r = ik.prepareChain(joint, options);
  expect(r.error).toBeUndefined();
  return r.joints;
};
// Element-wise ===, so that +0 and -0 count as equal (they are the same number).
const same = (a, b) => a.length === b.length && Array.from(a).every((x, i) => x === b[i]);

// A torso with two arms: root → spine → chest → (upper arm → forearm → hand) × 2, rest rotations
// off the axes and a non-unit scale on the chest, so frames, scales and a base with a parent matter.
function torso() {
  const names = ['root', 'spine', 'chest', 'l_upper', 'l_fore', 'l_hand', 'r_upper', 'r_fore', 'r_hand'];
  const parents = [-1, 0, 1, 2, 3, 4, 2, 6, 7];
  const offsets = [[0, 1, 0], [0, 0.2, 0], [0, 0.25, 0.02], [0.15, 0.1, 0], [0.28, 0, 0.01], [0.25, 0.01, 0],
    [-0.15, 0.1, 0], [-0.28, 0, 0.01], [-0.25, 0.01, 0]];
  const restLocal = new Float32Array(names.length * 10);
  const rand = random(11);
  for (let j = 0; j < names.length; j++) {
    const q = qaxis([rand() - 0.5, rand() - 0.5, rand() - 0.5], 0.4 * rand());
    const s = j === 2 ? [1.1, 0.9, 1.05] : [1, 1, 1];
    restLocal.set([...offsets[j], ...q, ...s], j * 10);
  }
  return { names, parents, restLocal };
}

// Solves the same targets with the general solver and the chain; every output must be identical.
function expectSameAsGeneral(ik, joint, targets, options = {}) {
  const joints = prepare(ik, joint, options);
  const { chainRoot, ...settings } = options;
  let restarts = 0;
  for (const target of targets) {
    const general = ik.solve({ effectors: [{ joint, target, chainRoot }], ...settings, chainPath: false });
    expect(general.ok).toBe(true);
    const residual = ik.solveChain(...target);
    const r = ik.chainResult;
    expect(r.iterations).toBe(general.iterations);
    expect(r.deadlockRestarts).toBe(general.deadlockRestarts);
    expect(r.converged).toBe(general.converged);
    expect(residual).toBe(r.residual);
    const pose = ik.chainPose();
    expect(pose.residual).toBe(general.residuals[0]);
    expect(same(pose.local, general.local)).toBe(true);
    expect(same(pose.modelPositions, general.modelPositions)).toBe(true);
    // The chain's positions are those of the pose, up to the FK's rounding.
    const positions = ik.chainPositions;
    joints.forEach((j, k) => {
      const a = Array.from(positions.subarray(3 * k, 3 * k + 3));
      expect(norm(sub(a, Array.from(general.modelPositions.subarray(3 * j, 3 * j + 3))))).toBeLessThan(1e-5);
    });
    restarts += r.deadlockRestarts;
  }
  return restarts;
}

describe('FABRIK chain fast path = general solver, bit for bit', () => {
  it.each([2, 3, 10])('%i-joint chain, reachable and unreachable targets', (joints) => {
    const ik = make(chain(joints, 0.3, [0, 0, 1]));
    const reach = 0.3 * (joints - 1);
    const rand = random(joints);
    const targets = Array.from({ length: 100 }, () => randomInShell(rand, 0, 1.3 * reach));
    expectSameAsGeneral(ik, joints - 1, targets, { tolerance: 1e-3, maxIterations: 64 });
    ik.dispose();
  });

  it('an arm of a torso: base with a parent, twisted and scaled start pose, stretch limits', () => {
    const sk = torso();
    const ik = make(sk);
    expect(ik.setLimits('l_fore', { length: [0.9, 1.2] }).ok).toBe(true);
    expect(ik.setLimits('l_hand', { length: [1, 1.3] }).ok).toBe(true);
    const pose = sk.restLocal.slice();
    pose.set(qmul(transformAt(pose, 3).q, qaxis([1, 0, 0], 0.8)), 3 * 10 + 3); // twist the upper arm
    pose.set(qmul(transformAt(pose, 1).q, qaxis([0, 0, 1], 0.3)), 1 * 10 + 3); // bend the spine (off the chain)
    const shoulder = fk(sk.parents, pose).pos[3];
    const rand = random(5);
    const targets = Array.from({ length: 100 }, () => randomInShell(rand, 0, 0.9).map((x, i) => x + shoulder[i]));
    expectSameAsGeneral(ik, 'l_hand', targets, { chainRoot: 'l_upper', pose });
    // From the skeleton root, through the spine.
    expectSameAsGeneral(ik, 'l_hand', targets.slice(0, 30), { pose, maxIterations: 10 });
    ik.dispose();
  });

  it('deadlock recovery: a collinear target restarts as in the general solver', () => {
    const ik = make(chain(3, 0.5));
    const restarts = expectSameAsGeneral(ik, 2, [[0, 0.6, 0], [0, 0.3, 0], [0, -0.5, 0]]);
    expect(restarts).toBeGreaterThan(0);
    prepare(ik, 2, {});
    ik.solveChain(0, 0.6, 0);
    expect(ik.chainResult.converged).toBe(true);
    ik.dispose();
  });

  it('the pose path keeps the twist of the start pose and its bones keep their length', () => {
    const sk = chain(4, 0.3);
    const ik = make(sk);
    const twisted = sk.restLocal.slice();
    twisted.set(qaxis([0, 1, 0], 0.7), 1 * 10 + 3);
    prepare(ik, 3, { pose: twisted });
    expect(ik.solveChain(0.35, 0.5, 0.2)).toBeLessThanOrEqual(1e-3);
    const { local: view, residual } = ik.chainPose();
    const local = view.slice(); // the next chainPose() overwrites the view
    expect(residual).toBeLessThanOrEqual(1e-3);
    const { pos } = fk(sk.parents, local);
    for (let j = 1; j < 4; j++) expect(norm(sub(pos[j], pos[j - 1]))).toBeCloseTo(0.3, 5);
    // Joint 1's bone direction moved, and its rotation is the input twist turned by the least rotation.
    prepare(ik, 3, {});
    ik.solveChain(0.35, 0.5, 0.2);
    const plain = transformAt(ik.chainPose().local, 1).q;
    const q = transformAt(local, 1).q;
    const delta = qmul([-plain[0], -plain[1], -plain[2], plain[3]], q);
    expect(Math.abs(delta[3])).toBeCloseTo(Math.cos(0.35), 4);
    ik.dispose();
  });
});

describe('FABRIK chain fast path: determinism, batch, views, bad input', () => {
  it('the same input gives bit-identical output on every run', () => {
    const ik = make(chain(10, 0.1, [0, 0, 1]));
    prepare(ik, 9, { maxIterations: 64 });
    ik.solveChain(0.3, 0.2, 0.1);
    const first = ik.chainPositions.slice();
    const pose = ik.chainPose().local.slice();
    for (let i = 0; i < 3; i++) {
      ik.solveChain(-0.5, 0.1, 0.3); // other work in between
      ik.solveChain(0.3, 0.2, 0.1);
      expect(Buffer.from(ik.chainPositions.slice().buffer).equals(Buffer.from(first.buffer))).toBe(true);
      expect(Buffer.from(ik.chainPose().local.slice().buffer).equals(Buffer.from(pose.buffer))).toBe(true);
    }
    ik.dispose();
  });

  it('solveChainMany (one call for all targets) gives the iterations and residuals of one solve per target', () => {
    const ik = make(chain(5, 0.3));
    prepare(ik, 4, { maxIterations: 64 });
    const rand = random(3);
    const targets = new Float32Array(60);
    for (let i = 0; i < 20; i++) targets.set(randomInShell(rand, 0.2, 1.4), 3 * i); // some out of reach
    let sum = 0, worst = 0, iterations = 0;
    for (let i = 0; i < 20; i++) {
      const r = ik.solveChain(targets[3 * i], targets[3 * i + 1], targets[3 * i + 2]);
      sum += r;
      worst = Math.max(worst, r);
      iterations += ik.chainResult.iterations;
    }
    const many = ik.solveChainMany(targets);
    expect(many.ok).toBe(true);
    expect(many.solves).toBe(20);
    expect(many.meanResidual).toBeCloseTo(sum / 20, 6);
    expect(many.maxResidual).toBe(worst);
    expect(many.iterations).toBeCloseTo(iterations / 20, 5);
    expect(worst).toBeGreaterThan(0.1);
    ik.dispose();
  });

  it('its views into the core stay valid across a memory growth', () => {
    const ik = make(chain(3, 0.5));
    prepare(ik, 2, {});
    ik.solveChain(0.3, 0.4, 0.2);
    const before = ik.chainPositions.slice();
    const buffer = ik.chainPositions.buffer;
    // A 48 MB batch grows the heap (its first target is refused, so nothing is solved).
    const big = new Float32Array(4e6 * 3);
    big[0] = NaN;
    expect(ik.solveChainMany(big).error).toMatch(/not a finite position/);
    expect(buffer.byteLength).toBe(0); // the old views are detached...
    ik.solveChain(0.3, 0.4, 0.2);
    expect(same(ik.chainPositions, before)).toBe(true); // ...and fetched again
    expect(ik.chainResult.converged).toBe(true);
    ik.dispose();
  });

  it('rotation limits, a free root, bad joints and a NaN target are refused with a message', () => {
    const ik = make(chain(4, 0.5));
    expect(ik.setLimits(1, { hinge: { axis: [1, 0, 0], min: 0, max: 2 } }).ok).toBe(true);
    expect(ik.prepareChain(3).error).toMatch(/joint 'j1' limits its rotation/);
    expect(ik.prepareChain(3, { chainRoot: 2 }).ok).toBe(true); // the hinge is above the chain
    ik.clearLimits();
    expect(ik.prepareChain(3, { fixedRoot: false }).error).toMatch(/fixedRoot must be true/);
    expect(ik.prepareChain('hand').error).toMatch(/'hand' is not a joint/);
    expect(ik.prepareChain(1, { chainRoot: 3 }).error).toMatch(/chain root 'j3' is not one of its ancestors/);
    expect(ik.prepareChain(3, { tolerance: 0 }).error).toMatch(/tolerance/);
    const zero = chain(4, 0.5);
    zero.restLocal.fill(0, 2 * 10, 2 * 10 + 3);
    expect(make(zero).prepareChain(3).error).toMatch(/zero-length bone: joint 'j2'/);

    prepare(ik, 3, {});
    ik.solveChain(0.5, 0.5, 0);
    const kept = ik.chainPositions.slice();
    expect(ik.solveChain(0, NaN, 0)).toBe(-1);
    expect(same(ik.chainPositions, kept)).toBe(true); // a refused target changes nothing
    expect(ik.solveChainMany(new Float32Array(4)).error).toMatch(/#T\*3/);
    expect(core.broken).toBe(false);
  });
});
