// Forward kinematics throughput (joint transforms per second) on a real CMU clip: our WASM
// core, our native build, and three.js's own skeleton update over the same local poses.
import { readFileSync } from 'node:fs';
import * as THREE from 'three';

const file = 'mocap/cmu_02_01_walk.bvh';

function threeSkeleton(names, parents, clipLocal, frames) {
  const bones = names.map(() => new THREE.Bone());
  parents.forEach((p, j) => p >= 0 && bones[p].add(bones[j]));
  const roots = bones.filter((b, j) => parents[j] < 0);
  const J = names.length;
  const pose = (f) => {
    for (let j = 0; j < J; j++) {
      const o = (f * J + j) * 10;
      const b = bones[j];
      b.position.set(clipLocal[o], clipLocal[o + 1], clipLocal[o + 2]);
      b.quaternion.set(clipLocal[o + 3], clipLocal[o + 4], clipLocal[o + 5], clipLocal[o + 6]);
      b.scale.set(clipLocal[o + 7], clipLocal[o + 8], clipLocal[o + 9]);
    }
    for (const r of roots) r.updateMatrixWorld(true);
  };
  const update = () => {
    let sink = 0;
    for (let f = 0; f < frames; f++) {
      pose(f);
      sink += bones[J - 1].matrixWorld.elements[12];
    }
    return sink;
  };
  // Largest distance between three.js's joint positions and `model` (#frames*#J*3) on any frame.
  const maxDifference = (model) => {
    let worst = 0;
    const p = new THREE.Vector3();
    for (let f = 0; f < frames; f++) {
      pose(f);
      for (let j = 0; j < J; j++) {
        p.setFromMatrixPosition(bones[j].matrixWorld);
        const o = (f * J + j) * 3;
        worst = Math.max(worst, Math.hypot(p.x - model[o], p.y - model[o + 1], p.z - model[o + 2]));
      }
    }
    return worst;
  };
  return { update, maxDifference };
}

export async function run({ core, hasData, dataPath, runNative, timeIt }) {
  if (!hasData) return [];
  const r = core.loadAsset(new Uint8Array(readFileSync(dataPath(file))), file);
  if (!r.ok) throw new Error(r.error);
  const { asset } = r;
  const { jointNames, parents, clips } = asset.info;
  const frames = clips[0].frames;
  const perCall = frames * jointNames.length;
  const name = `fk ${file.split('/').pop()} (${jointNames.length} joints x ${frames} frames)`;

  const wasm = timeIt(() => asset.fkThroughput(0, 1), { minMs: 1000 }) * perCall;
  const native = runNative('fk_bench', [dataPath(file), '1000']).ops_per_s;
  const threeFk = threeSkeleton(jointNames, parents, asset.clipLocal(0), frames);
  const three = timeIt(threeFk.update, { minMs: 1000 }) * perCall;
  // error: largest joint-position difference (m) between our FK and three.js's on any frame.
  const error = threeFk.maxDifference(asset.modelPositions(0));
  asset.dispose();
  return [
    { case: name, impl: 'rigless-wasm', ops_per_s: wasm, error },
    { case: name, impl: 'rigless-native', ops_per_s: native, error },
    { case: name, impl: 'three.js Bone.updateMatrixWorld', ops_per_s: three, error: 0 },
  ];
}
