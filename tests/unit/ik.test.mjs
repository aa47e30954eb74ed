// FABRIK solver (issue 3): convergence, best reach, limits on 1,000 targets, twist kept,
// a humanoid with four effectors, deadlock recovery, determinism and bad input.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { hasData, readData } from './data.mjs';
import { createIk, createIkFromAsset } from '../../wasm/js/ik.mjs';
import {
  chain, dot, fk, norm, normalize, qaxis, qconj, qmul, qrot, random, randomInShell, sub, transformAt, twistAngle,
} from './ik_helpers.mjs';

let core;
beforeAll(async () => {
  core = await loadCore();
});

const make = (skeleton) => {
  const r = createIk(core, skeleton);
  expect(r.error).toBeUndefined();
  return r.ik;
};
const allFinite = (arr) => Array.from(arr).every(Number.isFinite);

describe('FABRIK on chains', () => {
  it.each([2, 3, 10])('%i-joint chain converges below tolerance on reachable targets', (joints) => {
    const bone = 0.5;
    const reach = bone * (joints - 1);
    const sk = chain(joints, bone);
    const ik = make(sk);
    const rand = random(joints);
    const tolerance = 1e-3;
    for (let i = 0; i < 50; i++) {
      // One bone reaches only its sphere; longer chains anything in a shell inside their reach.
      const target = joints === 2 ? randomInShell(rand, reach, reach) : randomInShell(rand, 0.1 * reach, 0.9 * reach);
      const r = ik.solve({ effectors: [{ joint: joints - 1, target }], tolerance, maxIterations: 64 });
      expect(r.ok).toBe(true);
      expect(r.converged).toBe(true);
      expect(r.residuals[0]).toBeLessThanOrEqual(tolerance);
      // The pose is what the positions say, and bones keep their length.
      const { pos } = fk(sk.parents, r.local);
      expect(norm(sub(pos[joints - 1], target))).toBeLessThanOrEqual(tolerance + 1e-5);
      for (let j = 1; j < joints; j++) {
        expect(norm(sub(pos[j], pos[j - 1]))).toBeCloseTo(bone, 5);
        expect(norm(sub(pos[j], Array.from(r.modelPositions.slice(j * 3, j * 3 + 3))))).toBeLessThan(1e-5);
      }
    }
    ik.dispose();
  });

  it('an unreachable target gives the straight best reach and its residual', () => {
    const sk = chain(5, 0.25);
    const ik = make(sk);
    const target = [2, 1.5, -1];
    const r = ik.solve({ effectors: [{ joint: 4, target }] });
    expect(r.ok).toBe(true);
    expect(r.converged).toBe(false);
    const dir = normalize(target);
    const { pos } = fk(sk.parents, r.local);
    for (let j = 1; j < 5; j++) {
      // Every joint on the ray towards the target, at its distance along the chain.
      expect(norm(sub(pos[j], dir.map((x) => x * 0.25 * j)))).toBeLessThan(1e-4);
    }
    expect(r.residuals[0]).toBeCloseTo(norm(target) - 1, 4);
  });

  it('keeps the input twist: a twisted start pose stays twisted by the same angle', () => {
    const sk = chain(4, 0.3);
    const ik = make(sk);
    const twisted = sk.restLocal.slice();
    twisted.set(qaxis([0, 1, 0], 0.7), 1 * 10 + 3); // twist about the bone axis: moves no joint
    const target = [0.35, 0.5, 0.2];
    const a = ik.solve({ effectors: [{ joint: 3, target }] });
    const b = ik.solve({ effectors: [{ joint: 3, target }], pose: twisted });
    expect(a.converged && b.converged).toBe(true);
    for (let k = 0; k < 12; k++) expect(b.modelPositions[k]).toBeCloseTo(a.modelPositions[k], 4);
    const qa = transformAt(a.local, 1).q, qb = transformAt(b.local, 1).q;
    const delta = qmul(qconj(qa), qb); // b = a · twist about the bone axis
    expect(twistAngle(delta, [0, 1, 0])).toBeCloseTo(0.7, 3);
    expect(Math.abs(delta[3])).toBeCloseTo(Math.cos(0.35), 4);
  });
});

// A glTF/Mixamo-like chain: bones along each joint's local +X, rest rotations that bend it.
function bentChain() {
  const joints = 6;
  const names = [], parents = [], rest = new Float32Array(joints * 10);
  for (let j = 0; j < joints; j++) {
    names.push(`bone${j}`);
    parents.push(j - 1);
    if (j > 0) rest.set([0.3, 0, 0], j * 10);
    const q = j === 0 ? qaxis([0, 0, 1], Math.PI / 2) : qaxis([0.3, 1, 0.2], 0.25 * (j % 2 ? 1 : -1));
    rest.set(q, j * 10 + 3);
    rest.set([1, 1, 1], j * 10 + 7);
  }
  return { names, parents, restLocal: rest };
}

const LIMITS = {
  ball: { twist: [-0.3, 0.4], swing: [0.5, 0.3, 0.7, 0.2], length: [0.9, 1.15] },
  knee: { hinge: { axis: [0, 0, 1], min: 0, max: 2.4 }, length: [0.9, 1.15] },
};

describe('FABRIK with joint limits', () => {
  it('bone axes come from the rest pose (parent → child), not an assumed +Z', () => {
    const sk = bentChain();
    const ik = make(sk);
    const frames = ik.jointFrames();
    for (let j = 0; j < 5; j++) {
      const axis = Array.from(frames.slice(j * 9, j * 9 + 3));
      expect(norm(sub(axis, [1, 0, 0]))).toBeLessThan(1e-6);
      const u = Array.from(frames.slice(j * 9 + 3, j * 9 + 6)), v = Array.from(frames.slice(j * 9 + 6, j * 9 + 9));
      expect(Math.abs(dot(axis, u)) + Math.abs(dot(axis, v)) + Math.abs(dot(u, v))).toBeLessThan(1e-6);
    }
  });

  it('on 1,000 random targets no output breaks a swing, twist, hinge or length limit by > 1e-4', () => {
    const sk = bentChain();
    const ik = make(sk);
    const kind = ['ball', 'ball', 'knee', 'ball', 'ball', null];
    kind.forEach((k, j) => k && expect(ik.setLimits(j, LIMITS[k]).ok).toBe(true));
    for (let j = 1; j < 6; j++) if (!kind[j]) expect(ik.setLimits(j, { length: [0.9, 1.15] }).ok).toBe(true);
    const frames = ik.jointFrames();
    const rand = random(1000);
    const root = fk(sk.parents, sk.restLocal).pos[0];
    let worst = 0, converged = 0, hingeMin = Infinity;
    for (let i = 0; i < 1000; i++) {
      const target = randomInShell(rand, 0.2, 1.6).map((x, c) => x + root[c]);
      const r = ik.solve({ effectors: [{ joint: 5, target }], maxIterations: 24 });
      expect(r.ok).toBe(true);
      expect(allFinite(r.local) && allFinite(r.residuals)).toBe(true);
      if (r.converged) converged++;
      for (let j = 0; j < 6; j++) {
        const restQ = transformAt(sk.restLocal, j).q;
        const { q, t } = transformAt(r.local, j);
        if (j > 0) {
          const scale = norm(t) / 0.3;
          worst = Math.max(worst, 0.9 - scale, scale - 1.15);
        }
        if (!kind[j]) continue;
        const d = qmul(qconj(restQ), q);
        const f = frames.slice(j * 9, j * 9 + 9);
        const axis = [f[0], f[1], f[2]], u = [f[3], f[4], f[5]], v = [f[6], f[7], f[8]];
        if (kind[j] === 'knee') {
          const h = LIMITS.knee.hinge;
          const angle = twistAngle(d, h.axis);
          const rest = qmul(d, qconj(qaxis(h.axis, angle))); // what is left off the hinge axis
          worst = Math.max(worst, h.min - angle, angle - h.max, 2 * Math.atan2(norm(rest), Math.abs(rest[3])));
          hingeMin = Math.min(hingeMin, angle);
          continue;
        }
        const { twist, swing } = LIMITS.ball;
        const tw = twistAngle(d, axis);
        worst = Math.max(worst, twist[0] - tw, tw - twist[1]);
        const s = qrot(d, axis);
        const x = dot(s, u), y = dot(s, v);
        const phi = Math.atan2(Math.hypot(x, y), dot(s, axis));
        if (phi > 1e-6) {
          const a = Math.atan2(y, x);
          const rx = Math.cos(a) >= 0 ? swing[0] : swing[1], ry = Math.sin(a) >= 0 ? swing[2] : swing[3];
          const limit = 1 / Math.sqrt((Math.cos(a) / rx) ** 2 + (Math.sin(a) / ry) ** 2);
          worst = Math.max(worst, phi - limit);
        }
      }
    }
    expect(worst).toBeLessThanOrEqual(1e-4);
    expect(hingeMin).toBeGreaterThanOrEqual(-1e-4); // the knee never bends backwards
    expect(converged).toBeGreaterThan(100); // most targets in the shell are outside the limited reach
  });

  it('min > max and other bad limits are refused with a message', () => {
    const ik = make(chain(3));
    expect(ik.setLimits('j1', { twist: [0.5, -0.5] })).toMatchObject({ ok: false, error: expect.stringMatching(/j1.*twist min .*> max/) });
    expect(ik.setLimits(1, { hinge: { axis: [0, 0, 0], min: 0, max: 1 } }).error).toMatch(/hinge axis has zero length/);
    expect(ik.setLimits(1, { length: [1.2, 1.1] }).error).toMatch(/0 < min <= max/);
    expect(ik.setLimits(1, { swing: [-1, 0, 0, 0] }).error).toMatch(/swing angles/);
    expect(ik.setLimits('nope', {}).error).toMatch(/not a joint/);
  });
});

const HUMANOID = `HIERARCHY
ROOT Hips
{
  OFFSET 0 95 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Chest
    {
      OFFSET 0 20 2
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT Neck
      {
        OFFSET 0 22 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 18 0
        }
      }
      JOINT LeftShoulder
      {
        OFFSET 16 18 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT LeftElbow
        {
          OFFSET 28 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT LeftWrist
          {
            OFFSET 25 0 0
            CHANNELS 3 Zrotation Xrotation Yrotation
            End Site
            {
              OFFSET 8 0 0
            }
          }
        }
      }
      JOINT RightShoulder
      {
        OFFSET -16 18 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT RightElbow
        {
          OFFSET -28 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT RightWrist
          {
            OFFSET -25 0 0
            CHANNELS 3 Zrotation Xrotation Yrotation
            End Site
            {
              OFFSET -8 0 0
            }
          }
        }
      }
    }
  }
  JOINT LeftHip
  {
    OFFSET 9 -6 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftKnee
    {
      OFFSET 0 -42 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT LeftAnkle
      {
        OFFSET 0 -42 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 -5 12
        }
      }
    }
  }
  JOINT RightHip
  {
    OFFSET -9 -6 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT RightKnee
    {
      OFFSET 0 -42 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT RightAnkle
      {
        OFFSET 0 -42 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 -5 12
        }
      }
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.0333333
${Array(6 + 15 * 3).fill(0).join(' ')}
`;

describe('FABRIK on a humanoid', () => {
  it('both feet and both hands as effectors converge (targets from a random reachable pose)', () => {
    const loaded = core.loadAsset(new TextEncoder().encode(HUMANOID), 'humanoid.bvh', { unitScale: 0.01 });
    expect(loaded.error).toBeUndefined();
    const asset = loaded.asset;
    const { ok, ik, error } = createIkFromAsset(core, asset);
    expect(error).toBeUndefined();
    expect(ok).toBe(true);
    const { parents } = asset.info;
    const rest = asset.restLocal();
    const ends = ['LeftWrist', 'RightWrist', 'LeftAnkle', 'RightAnkle'];
    const rand = random(7);
    let iterations = 0;
    for (let trial = 0; trial < 20; trial++) {
      const posed = rest.slice();
      for (let j = 1; j < parents.length; j++) {
        const axis = [rand() - 0.5, rand() - 0.5, rand() - 0.5];
        posed.set(qmul(transformAt(rest, j).q, qaxis(axis, 0.6 * rand())), j * 10 + 3);
      }
      const want = fk(parents, posed).pos;
      const effectors = ends.map((name) => ({ joint: name, target: want[ik.jointIndex(name)] }));
      const r = ik.solve({ effectors, tolerance: 2e-3, maxIterations: 200 });
      expect(r.ok).toBe(true);
      expect(r.converged).toBe(true);
      for (const res of r.residuals) expect(res).toBeLessThanOrEqual(2e-3);
      // The root stays where it was (fixed root).
      expect(norm(sub(Array.from(r.modelPositions.slice(0, 3)), fk(parents, rest).pos[0]))).toBeLessThan(1e-6);
      iterations += r.iterations;
    }
    expect(iterations / 20).toBeLessThan(200);
    ik.dispose();
    asset.dispose();
  });
});

describe('FABRIK on real rigs', () => {
  // A BVH (bones along +Y offsets, a zero-length LHipJoint above the legs) and a glTF rig under a
  // Z-up root: feet lifted from the clip's first frame, legs as chains from the upper legs.
  const rigs = [
    { file: 'mocap/cmu_02_01_walk.bvh', legs: [['LeftFoot', 'LeftUpLeg'], ['RightFoot', 'RightUpLeg']] },
    { file: 'gltf/CesiumMan.glb', legs: [['leg_joint_L_3', 'leg_joint_L_1'], ['leg_joint_R_3', 'leg_joint_R_1']] },
  ];
  it.skipIf(!hasData).each(rigs)('$file: lifted feet are reached and nothing above the legs moves', ({ file, legs }) => {
    const loaded = core.loadAsset(readData(file), file);
    expect(loaded.error).toBeUndefined();
    const { asset } = loaded;
    const { ik } = createIkFromAsset(core, asset);
    const J = asset.info.jointNames.length;
    const pose = asset.clipLocal(0).slice(0, J * 10);
    const start = asset.modelPositions(0);
    const lift = 0.03 * asset.info.figureHeight;
    const effectors = legs.map(([foot, root]) => {
      const j = ik.jointIndex(foot);
      return { joint: foot, chainRoot: root, target: [start[j * 3], start[j * 3 + 1] + lift, start[j * 3 + 2] + lift / 2] };
    });
    const r = ik.solve({ effectors, pose, maxIterations: 64 });
    expect(r.error).toBeUndefined();
    expect(r.converged).toBe(true);
    const moved = new Set(legs.flatMap(([foot, root]) => {
      const out = [];
      for (let j = ik.jointIndex(foot); j !== ik.jointIndex(root); j = asset.info.parents[j]) out.push(j);
      return [...out, ik.jointIndex(root)];
    }));
    for (let j = 0; j < J; j++) {
      if (moved.has(j)) continue;
      for (let k = 0; k < 10; k++) expect(r.local[j * 10 + k]).toBeCloseTo(pose[j * 10 + k], 6);
    }
    ik.dispose();
    asset.dispose();
  });
});

describe('FABRIK deadlock recovery', () => {
  // A straight chain and a target on its own line: every pass keeps the chain on the line,
  // so plain FABRIK makes no progress at all.
  it('a collinear target deadlocks without recovery and is solved with it', () => {
    const ik = make(chain(3, 0.5));
    const target = [0, 0.6, 0];
    const stuck = ik.solve({ effectors: [{ joint: 2, target }], deadlockWindow: 1000 });
    expect(stuck.converged).toBe(false);
    expect(stuck.residuals[0]).toBeCloseTo(0.4, 4);
    const r = ik.solve({ effectors: [{ joint: 2, target }] });
    expect(r.converged).toBe(true);
    expect(r.deadlockRestarts).toBeGreaterThan(0);
    expect(r.residuals[0]).toBeLessThanOrEqual(1e-3);
  });

  it('a straight leg with a hinge knee recovers and bends the right way', () => {
    const ik = make(chain(3, 0.45, [0, -1, 0]));
    expect(ik.setLimits(1, { hinge: { axis: [1, 0, 0], min: 0, max: 2.5 } }).ok).toBe(true);
    const r = ik.solve({ effectors: [{ joint: 2, target: [0, -0.7, 0] }], deadlockStep: 0.2 });
    expect(r.converged).toBe(true);
    expect(r.deadlockRestarts).toBeGreaterThan(0);
    const knee = transformAt(r.local, 1).q;
    const angle = twistAngle(knee, [1, 0, 0]);
    expect(angle).toBeGreaterThan(0);
    expect(angle).toBeLessThanOrEqual(2.5 + 1e-4);
  });

  it('recovery is bounded: an impossible hinge target returns the best pose after at most a full turn', () => {
    const ik = make(chain(3, 0.45, [0, -1, 0]));
    expect(ik.setLimits(1, { hinge: { axis: [1, 0, 0], min: 0, max: 0.3 } }).ok).toBe(true);
    const r = ik.solve({ effectors: [{ joint: 2, target: [0, -0.3, 0.1] }], deadlockStep: 0.5, maxIterations: 16 });
    expect(r.ok).toBe(true);
    expect(r.converged).toBe(false);
    expect(r.deadlockRestarts).toBeLessThanOrEqual(Math.ceil((2 * Math.PI) / 0.5) - 1);
    expect(r.iterations).toBeLessThanOrEqual(16 * Math.ceil((2 * Math.PI) / 0.5));
    expect(allFinite(r.local)).toBe(true);
  });
});

describe('FABRIK determinism and bad input', () => {
  it('the same input gives bit-identical output on every run', () => {
    const sk = bentChain();
    const ik = make(sk);
    ik.setLimits(2, LIMITS.knee);
    const job = { effectors: [{ joint: 5, target: [0.2, 0.9, 0.3] }] };
    const first = ik.solve(job);
    ik.solve({ effectors: [{ joint: 4, target: [-0.5, 0.2, 0.1] }] }); // dirty the solver's scratch memory
    for (let i = 0; i < 3; i++) {
      const again = ik.solve(job);
      expect(Buffer.from(again.local.buffer).equals(Buffer.from(first.local.buffer))).toBe(true);
      expect(again.iterations).toBe(first.iterations);
    }
  });

  it('the prepared loop in the core (solveMany) gives the residuals and iterations of one solve() per target', () => {
    const sk = chain(5, 0.3);
    const ik = make(sk);
    const rand = random(7);
    const targets = new Float32Array(60);
    for (let i = 0; i < 20; i++) targets.set(randomInShell(rand, 0.2, 1.4), 3 * i); // some out of reach
    const options = { tolerance: 1e-3, maxIterations: 64 };
    const many = ik.solveMany(4, targets, options);
    expect(many.ok).toBe(true);
    let sum = 0, worst = 0, iterations = 0;
    for (let i = 0; i < 20; i++) {
      const r = ik.solve({ effectors: [{ joint: 4, target: Array.from(targets.subarray(3 * i, 3 * i + 3)) }], ...options });
      sum += r.residuals[0];
      worst = Math.max(worst, r.residuals[0]);
      iterations += r.iterations;
    }
    expect(many.solves).toBe(20);
    expect(many.meanResidual).toBe(sum / 20);
    expect(many.maxResidual).toBe(worst);
    expect(many.iterations).toBe(iterations / 20);
    expect(worst).toBeGreaterThan(0.1); // the unreachable ones are in the set
  });

  it('NaN target, unknown effector, zero-length bone and cyclic parents are clear errors', () => {
    const ik = make(chain(4, 0.5));
    const nan = ik.solve({ effectors: [{ joint: 3, target: [0, NaN, 0] }] });
    expect(nan).toEqual({ ok: false, error: expect.stringMatching(/effector 0 \('j3'\): target is not a finite position/) });
    expect(ik.solve({ effectors: [{ joint: 'hand', target: [0, 1, 0] }] }).error).toMatch(/'hand' is not a joint/);
    expect(ik.solve({ effectors: [] }).error).toMatch(/no effectors/);
    expect(ik.solve({ effectors: [{ joint: 3, target: [0, 1, 0] }], tolerance: -1 }).error).toMatch(/tolerance/);
    expect(ik.solve({ effectors: [{ joint: 3, target: [0, 1, 0], chainRoot: 3 }, { joint: 2, target: [0, 1, 0], chainRoot: 3 }] }).error)
      .toMatch(/chain root 'j3' is not one of its ancestors/);

    const zero = chain(4, 0.5);
    zero.restLocal.fill(0, 2 * 10, 2 * 10 + 3);
    const zik = make(zero);
    expect(zik.solve({ effectors: [{ joint: 3, target: [0, 0.5, 0] }] }).error).toMatch(/zero-length bone: joint 'j2'/);
    // Below the zero-length bone the chain is fine.
    expect(zik.solve({ effectors: [{ joint: 3, target: [0.5, 0.5, 0], chainRoot: 2 }] }).converged).toBe(true);

    const cyclic = chain(3);
    cyclic.parents = [2, 0, 1];
    expect(createIk(core, cyclic).error).toMatch(/cyclic parents: joint 'j0' is its own ancestor/);
    expect(createIk(core, { ...chain(2), parents: [-1] }).error).toMatch(/expected #J names/);
    expect(core.broken).toBe(false);
  });
});
