// glTF / GLB import on the real files (checked against the file's own JSON and against three.js
// playing the same animations), on small files that exercise each feature, and on broken files.
import { describe, expect, it } from 'vitest';
import { AnimationMixer, LoopOnce, Vector3 } from 'three';
import { validateBytes } from 'gltf-validator';
import { loadCore } from '../../wasm/js/core.mjs';
import { gltfFiles, hasData, readData } from './data.mjs';
import { GltfDoc, nodeIndexOfJoints, packGlb, threeLoad, unpackGltf, withoutImages } from './gltf_fixtures.mjs';

const core = await loadCore();

function load(bytes, name) {
  const r = core.loadAsset(bytes, name);
  if (!r.ok) throw new Error(r.error);
  return r.asset;
}

// Skin joints plus their ancestors, from the file's JSON: the skeleton the importer must build.
function expectedJointNodes(json) {
  const parent = new Map();
  json.nodes.forEach((n, i) => (n.children ?? []).forEach((c) => parent.set(c, i)));
  const wanted = new Set();
  for (const s of json.skins ?? []) for (let j of s.joints) for (; j !== undefined && !wanted.has(j); j = parent.get(j)) wanted.add(j);
  return { wanted, parent };
}

function animationRange(json, anim) {
  let t0 = Infinity, t1 = -Infinity;
  for (const c of anim.channels) {
    if (c.target.path === 'weights') continue;
    const acc = json.accessors[anim.samplers[c.sampler].input];
    t0 = Math.min(t0, acc.min[0]);
    t1 = Math.max(t1, acc.max[0]);
  }
  return { t0, t1 };
}

describe.skipIf(!hasData)('glTF import of the real files in ../shared/data/gltf', () => {
  for (const file of gltfFiles) {
    it(`${file}: skeleton, clips and meshes agree with the file`, () => {
      const bytes = readData(file);
      const { json } = unpackGltf(bytes);
      const asset = load(bytes, file);
      const { info } = asset;
      const { wanted, parent } = expectedJointNodes(json);
      expect(info.jointNames.length).toBe(wanted.size);
      const nodeOf = nodeIndexOfJoints(json, info.jointNames);
      expect(new Set(nodeOf)).toEqual(wanted); // names exactly as in the file
      info.parents.forEach((p, j) => {
        expect(p).toBeLessThan(j);
        expect(p < 0 ? undefined : nodeOf[p]).toBe(parent.get(nodeOf[j]));
      });
      expect(info.clips.length).toBe((json.animations ?? []).length);
      info.clips.forEach((clip, k) => {
        const { t0, t1 } = animationRange(json, json.animations[k]);
        expect(clip.duration).toBeCloseTo(t1 - t0, 4);
        expect(clip.frames).toBe(Math.round((t1 - t0) * clip.fps) + 1);
      });
      const meshNodes = json.nodes.filter((n) => n.mesh !== undefined);
      expect(info.meshes.length).toBe(meshNodes.length);
      meshNodes.forEach((n, k) => {
        const triangles = json.meshes[n.mesh].primitives.reduce(
          (sum, p) => sum + json.accessors[p.indices ?? p.attributes.POSITION].count / 3,
          0,
        );
        expect(info.meshes[k].triangles).toBe(triangles);
        const m = asset.mesh(k);
        expect(m.inverseBind.length).toBe(16 * info.jointNames.length);
        for (let v = 0; v < m.positions.length / 3; ++v) {
          const w = m.skinWeights.subarray(4 * v, 4 * v + 4);
          expect(Math.abs(w[0] + w[1] + w[2] + w[3] - 1)).toBeLessThan(1e-5);
          for (let c = 0; c < 4; ++c) if (w[c] > 0) expect(m.skinJoints[4 * v + c]).toBeLessThan(info.jointNames.length);
        }
      });
      asset.dispose();
    });

    it(`${file}: every frame of every clip matches three.js playing the file`, async () => {
      const bytes = readData(file);
      const { json } = unpackGltf(bytes);
      const asset = load(bytes, file);
      const gltf = await threeLoad(withoutImages(bytes));
      const byNode = new Map();
      gltf.scene.traverse((o) => {
        const a = gltf.parser.associations.get(o);
        if (a?.nodes !== undefined && !o.isSkinnedMesh && !byNode.has(a.nodes)) byNode.set(a.nodes, o);
      });
      const objects = nodeIndexOfJoints(json, asset.info.jointNames).map((n) => byNode.get(n));
      expect(objects.every(Boolean)).toBe(true);
      const size = Math.max(1, asset.info.figureHeight);
      let worst = 0;
      asset.info.clips.forEach((clip, k) => {
        const { t0 } = animationRange(json, json.animations[k]);
        const mixer = new AnimationMixer(gltf.scene);
        const action = mixer.clipAction(gltf.animations[k]);
        action.setLoop(LoopOnce, 1);
        action.clampWhenFinished = true;
        action.play();
        const ours = asset.modelPositions(k);
        const p = new Vector3();
        for (let f = 0; f < clip.frames; ++f) {
          mixer.setTime(t0 + f / clip.fps);
          gltf.scene.updateMatrixWorld(true);
          objects.forEach((o, j) => {
            o.getWorldPosition(p);
            const at = (f * objects.length + j) * 3;
            worst = Math.max(worst, Math.abs(p.x - ours[at]), Math.abs(p.y - ours[at + 1]), Math.abs(p.z - ours[at + 2]));
          });
        }
        mixer.stopAllAction();
      });
      expect(worst).toBeLessThan(1e-4 * size);
      asset.dispose();
    });
  }

  it('CesiumMan: the Z_UP and Armature ancestors are joints, so the figure stands on +Y', () => {
    const asset = load(readData('gltf/CesiumMan.glb'), 'CesiumMan.glb');
    expect(asset.info.jointNames.slice(0, 2)).toEqual(['Z_UP', 'Armature']);
    expect(asset.info.notes.join('\n')).toMatch(/ancestor.*Z_UP, Armature/);
    expect(asset.info.figureHeight).toBeGreaterThan(1.0);
    expect(asset.info.figureHeight).toBeLessThan(2.0);
    expect(asset.info.clips[0].fps).toBe(24);
    asset.dispose();
  });

  it('Fox: three clips, a note that it is not in metres, and no rescaling', () => {
    const asset = load(readData('gltf/Fox.glb'), 'Fox.glb');
    expect(asset.info.clips.map((c) => c.name)).toEqual(['Survey', 'Walk', 'Run']);
    expect(asset.info.unitScale).toBe(1);
    expect(asset.info.figureHeight).toBeGreaterThan(10);
    expect(asset.info.notes.join('\n')).toMatch(/not in metres/);
    expect(asset.info.notes.join('\n')).toMatch(/'Run' keys are not uniform: resampled at 30/);
    asset.dispose();
  });

  it('Quaternius robot: 14 meshes, 14 clips; RiggedSimple: embedded buffer', () => {
    const robot = load(readData('gltf/Quaternius_robot.glb'), 'robot.glb');
    expect(robot.info.meshes.length).toBe(14);
    expect(robot.info.clips.length).toBe(14);
    expect(robot.info.clips.map((c) => c.name)).toContain('Robot_Walking');
    robot.dispose();
    const simple = load(readData('gltf/RiggedSimple.gltf'), 'RiggedSimple.gltf');
    expect(simple.info.format).toBe('gltf');
    expect(simple.info.meshes[0].vertices).toBeGreaterThan(0);
    simple.dispose();
  });
});

// Two-node hierarchy whose second node is unnamed, with one animation per interpolation case.
function animationDoc() {
  const d = new GltfDoc();
  d.node({ name: 'root', translation: [0, 1, 0], children: [1] });
  d.node({ translation: [0, 0.5, 0] });
  d.json.scenes[0].nodes = [0];
  const f32 = (a) => new Float32Array(a);
  const s = Math.SQRT1_2;
  const anim = (name, node, path, interpolation, times, values, type) => {
    const input = d.accessor(f32(times), 'SCALAR', { min: [Math.min(...times)], max: [Math.max(...times)] });
    const output = d.accessor(f32(values), type);
    (d.json.animations ??= []).push({ name, samplers: [{ input, output, interpolation }], channels: [{ sampler: 0, target: { node, path } }] });
  };
  anim('step', 0, 'translation', 'STEP', [0, 0.5, 1], [0, 0, 0, 1, 0, 0, 2, 0, 0], 'VEC3');
  // q1 is -(90° about Y): the shortest path passes through +45°, the long one through 135°.
  anim('slerp', 1, 'rotation', 'LINEAR', [0, 1], [0, 0, 0, 1, 0, -s, 0, -s], 'VEC4');
  // in0, v0, out0, in1, v1, out1
  anim('cubic', 0, 'translation', 'CUBICSPLINE', [0, 1], [0, 0, 0, 0, 0, 0, 3, 0, 0, 0, 0, 0, 1, 0, 0, 5, 5, 5], 'VEC3');
  anim('uneven', 0, 'translation', 'LINEAR', [0, 0.1, 0.35, 1], [0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0], 'VEC3');
  return d;
}

describe('glTF animation sampling', () => {
  const asset = load(animationDoc().gltf(), 'anim.gltf');
  const info = asset.info;
  const clip = (name) => info.clips.findIndex((c) => c.name === name);
  // local transform of joint j at frame f: [tx ty tz qx qy qz qw sx sy sz]
  const local = (k, f, j) => Array.from(asset.clipLocal(k).subarray((f * 2 + j) * 10, (f * 2 + j) * 10 + 10));

  it('names exactly as in the file; an unnamed node gets node_<index> and a note', () => {
    expect(info.jointNames).toEqual(['root', 'node_1']);
    expect(info.parents).toEqual([-1, 0]);
    expect(info.notes.join('\n')).toMatch(/unnamed/);
  });

  it('STEP holds each key until the next; 2 fps keys are sampled 15 times finer at 30 fps', () => {
    const k = clip('step');
    expect(info.clips[k]).toMatchObject({ fps: 30, frames: 31 });
    expect(local(k, 14, 0)[0]).toBe(0);
    expect(local(k, 15, 0)[0]).toBe(1);
    expect(local(k, 30, 0)[0]).toBe(2);
    expect(local(k, 15, 0).slice(1, 3)).toEqual([0, 0]);
    expect(local(k, 15, 1)[1]).toBe(0.5); // unkeyed channels keep the rest value
  });

  it('LINEAR rotation takes the shortest path (slerp through 45°, not 135°)', () => {
    const k = clip('slerp');
    const [, , , qx, , qz, qw] = local(k, 15, 1);
    const angle = 2 * Math.acos(Math.min(1, Math.abs(qw)));
    expect(angle).toBeCloseTo(Math.PI / 4, 5);
    expect(Math.hypot(qx, qz)).toBeLessThan(1e-6);
  });

  it('CUBICSPLINE is the Hermite curve of the values and tangents', () => {
    const k = clip('cubic');
    const u = 0.5; // frame 15 of 31 over one second
    const h10 = u ** 3 - 2 * u * u + u, h01 = -2 * u ** 3 + 3 * u * u, h11 = u ** 3 - u * u;
    const [x, y, z] = local(k, 15, 0);
    expect(x).toBeCloseTo(h10 * 3 + h01 * 1, 6); // out-tangent of key 0 = (3,0,0), value 1 = (1,0,0)
    expect(y).toBeCloseTo(h11 * 0, 6);
    expect(z).toBeCloseTo(0, 6);
  });

  it('non-uniform keys are resampled at 30 fps, hitting the keys on the grid, with a note', () => {
    const k = clip('uneven');
    expect(info.clips[k]).toMatchObject({ fps: 30, frames: 31 });
    expect(local(k, 3, 0)[0]).toBeCloseTo(1, 5); // t = 0.1
    expect(local(k, 30, 0)[0]).toBeCloseTo(3, 6);
    expect(info.notes.join('\n')).toMatch(/'uneven' keys are not uniform/);
  });
});

// A skinned quad as a strip plus the same quad as a fan, with interleaved positions/normals
// (byteStride), normalized byte UVs and weights, byte joints, a sparse morph target, and an
// unskinned prop node under a joint.
function meshDoc() {
  const d = new GltfDoc();
  d.node({ name: 'quad', mesh: 0, skin: 0 });
  d.node({ name: 'hip', translation: [0, 1, 0], children: [2] });
  d.node({ name: 'knee', translation: [0, -0.5, 0], children: [3] });
  d.node({ name: 'prop', translation: [0, 0, 2], mesh: 1 });
  d.json.scenes[0].nodes = [0, 1];
  const interleaved = new Float32Array([0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1, 1, 1, 0, 0, 0, 2]);
  const view = d.view(interleaved, { byteStride: 24 });
  d.json.accessors.push({ bufferView: view, componentType: 5126, type: 'VEC3', count: 4, min: [0, 0, 0], max: [1, 1, 0] });
  d.json.accessors.push({ bufferView: view, byteOffset: 12, componentType: 5126, type: 'VEC3', count: 4 });
  const uv = d.accessor(new Uint8Array([0, 0, 255, 0, 0, 255, 255, 255]), 'VEC2', { normalized: true });
  const joints = d.accessor(new Uint8Array([0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 0]), 'VEC4');
  const weights = d.accessor(new Uint8Array([128, 127, 0, 0, 100, 100, 0, 0, 255, 0, 0, 0, 0, 0, 0, 0]), 'VEC4', { normalized: true });
  const strip = d.accessor(new Uint16Array([0, 1, 2, 3]), 'SCALAR');
  // sparse: zeros except vertex 2, lifted by 1 along Z
  const si = d.view(new Uint8Array([2, 0, 0, 0]));
  const sv = d.view(new Float32Array([0, 0, 1]));
  d.json.accessors.push({
    componentType: 5126, type: 'VEC3', count: 4, min: [0, 0, 0], max: [0, 0, 1],
    sparse: { count: 1, indices: { bufferView: si, componentType: 5121 }, values: { bufferView: sv } },
  });
  const morph = d.json.accessors.length - 1;
  const ibm = d.accessor(new Float32Array([
    1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -0.5, 0, 1, // knee: translate -0.5 in y
    1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1, // hip
  ]), 'MAT4');
  const attributes = { POSITION: 0, NORMAL: 1, TEXCOORD_0: uv, JOINTS_0: joints, WEIGHTS_0: weights };
  const tri = d.accessor(new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]), 'VEC3');
  d.json.meshes = [
    {
      name: 'quad',
      extras: { targetNames: ['lift'] },
      primitives: [
        { attributes, indices: strip, mode: 5, targets: [{ POSITION: morph }] },
        { attributes, mode: 6, targets: [{ POSITION: morph }] },
      ],
    },
    { name: 'prop', primitives: [{ attributes: { POSITION: tri } }] },
  ];
  d.json.skins = [{ joints: [2, 1], inverseBindMatrices: ibm }];
  const input = d.accessor(new Float32Array([0, 1]), 'SCALAR', { min: [0], max: [1] });
  const w = d.accessor(new Float32Array([0, 1]), 'SCALAR');
  d.json.animations = [{ name: 'blink', samplers: [{ input, output: w }], channels: [{ sampler: 0, target: { node: 0, path: 'weights' } }] }];
  return d;
}

describe('glTF mesh import', () => {
  for (const kind of ['glb', 'gltf']) {
    it(`${kind}: strips, fans, byteStride, normalized bytes, sparse morphs and skin remapping`, () => {
      const d = meshDoc();
      const asset = load(kind === 'glb' ? d.glb() : d.gltf(), `mesh.${kind}`);
      const { info } = asset;
      expect(info.jointNames).toEqual(['hip', 'knee']);
      expect(info.meshes.map((m) => [m.name, m.vertices, m.triangles, m.skinned, m.morphTargets])).toEqual([
        ['quad', 8, 4, true, 1],
        ['prop', 3, 1, true, 0],
      ]);
      const m = asset.mesh(0);
      // strip {v0,v1,v2},{v1,v3,v2}; fan {v1,v2,v0},{v2,v3,v0} on the second copy (base 4)
      expect(Array.from(m.indices)).toEqual([0, 1, 2, 1, 3, 2, 5, 6, 4, 6, 7, 4]);
      expect(Array.from(m.positions.subarray(9, 12))).toEqual([1, 1, 0]);
      expect(Array.from(m.normals.subarray(9, 12))).toEqual([0, 0, 2]); // read through the stride, as stored
      expect(Array.from(m.uvs.subarray(0, 8))).toEqual([0, 0, 1, 0, 0, 1, 1, 1]);
      // skin joint 0 is node 2 (knee = joint 1), skin joint 1 is node 1 (hip = joint 0)
      expect(Array.from(m.skinJoints.subarray(0, 2))).toEqual([1, 0]);
      expect(m.skinWeights[0]).toBeCloseTo(128 / 255, 6);
      expect(m.skinWeights[0] + m.skinWeights[1]).toBeCloseTo(1, 6);
      expect(Array.from(m.skinWeights.subarray(4, 6))).toEqual([0.5, 0.5]); // 100+100 of 255 → normalised
      expect(Array.from(m.skinWeights.subarray(12, 16))).toEqual([1, 0, 0, 0]); // zero weights → first joint
      expect(info.notes.join('\n')).toMatch(/without skin weight/);
      expect(m.inverseBind[16 + 13]).toBeCloseTo(-0.5); // knee (joint 1)
      expect(m.inverseBind[13]).toBeCloseTo(-1); // hip (joint 0)
      expect(m.morphTargets[0].name).toBe('lift');
      expect(Array.from(m.morphTargets[0].deltas)).toEqual([0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0]);
      // the node's weights channel (keys 0 → 1 over 1 s) is sampled on the clip's 30 fps frames
      const [blink] = info.clips;
      expect(blink.frames).toBe(31);
      expect(blink.morphWeights.map((w) => [w.mesh, w.targets, w.weights.length])).toEqual([[0, 1, 31]]);
      blink.morphWeights[0].weights.forEach((w, f) => expect(w).toBeCloseTo(f / 30, 6));
      // prop: baked to model space (hip + knee + own translation) and bound rigidly to the knee
      const prop = asset.mesh(1);
      expect(Array.from(prop.positions.subarray(0, 3))).toEqual([0, 0.5, 2]);
      expect(Array.from(prop.skinJoints.subarray(0, 4))).toEqual([1, 0, 0, 0]);
      expect(prop.inverseBind[16 + 13]).toBeCloseTo(-0.5);
      expect(info.notes.join('\n')).toMatch(/bound rigidly/);
      asset.dispose();
    });
  }
});

describe('GLB export of the features above', () => {
  it('morph targets (names, deltas), UVs and the rigid prop survive a validated round trip', async () => {
    const asset = load(meshDoc().glb(), 'mesh.glb');
    const r = asset.export('glb');
    expect(r.ok).toBe(true);
    const report = await validateBytes(r.bytes);
    expect(report.issues.messages.filter((m) => m.severity === 0)).toEqual([]);
    const again = load(r.bytes, 'again.glb');
    expect(again.info.meshes).toEqual(asset.info.meshes);
    const [m0, m1] = [asset.mesh(0), again.mesh(0)];
    expect(m1.morphTargets.map((t) => t.name)).toEqual(['lift']);
    expect(Array.from(m1.morphTargets[0].deltas)).toEqual(Array.from(m0.morphTargets[0].deltas));
    expect(Array.from(m1.uvs)).toEqual(Array.from(m0.uvs));
    expect(Array.from(m1.indices)).toEqual(Array.from(m0.indices));
    // normals are written unit length (the validator requires it)
    expect(Math.hypot(...m1.normals.subarray(9, 12))).toBeCloseTo(1, 6);
    expect(Array.from(again.mesh(1).positions)).toEqual(Array.from(asset.mesh(1).positions));
    asset.dispose();
    again.dispose();
  });
});

describe('a static mesh without skin or animation', () => {
  it('imports as a baked mesh with no joints and exports a valid GLB', async () => {
    const d = new GltfDoc();
    d.node({ name: 'base', scale: [2, 2, 2], children: [1] });
    d.node({ name: 'tri', translation: [1, 0, 0], mesh: 0 });
    d.json.scenes[0].nodes = [0];
    const pos = d.accessor(new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]), 'VEC3', { min: [0, 0, 0], max: [1, 1, 0] });
    d.json.meshes = [{ primitives: [{ attributes: { POSITION: pos } }] }];
    const asset = load(d.glb(), 'static.glb');
    expect(asset.info.jointNames).toEqual([]);
    expect(Array.from(asset.mesh(0).positions)).toEqual([2, 0, 0, 4, 0, 0, 2, 2, 0]); // base * tri
    expect(asset.mesh(0).skinJoints).toBeUndefined();
    const r = asset.export('glb');
    expect(r.ok).toBe(true);
    expect((await validateBytes(r.bytes)).issues.numErrors).toBe(0);
    const again = load(r.bytes, 'again.glb');
    expect(Array.from(again.mesh(0).positions)).toEqual(Array.from(asset.mesh(0).positions));
    asset.dispose();
    again.dispose();
  });
});

describe('broken glTF files are error values that say where, never aborts', () => {
  const expectError = (bytes, name, pattern) => {
    const r = core.loadAsset(bytes, name);
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(pattern);
    expect(core.broken).toBe(false);
  };
  const json = (o) => new TextEncoder().encode(JSON.stringify(o));

  it.skipIf(!hasData)('a truncated GLB', () => {
    const whole = readData('gltf/CesiumMan.glb');
    for (const n of [10, 24, 1000, whole.length >> 1, whole.length - 4]) expectError(whole.subarray(0, n), 'cut.glb', /cut\.glb: ./);
  });

  it('JSON garbage and a GLB with garbage JSON', () => {
    expectError(new TextEncoder().encode('{"asset": {"version": "2.0"}, "nodes": [{,,,'), 'bad.gltf', /bad\.gltf: .*(JSON|parse)/i);
    expectError(packGlb({}, null).fill(0x7b, 20), 'bad.glb', /bad\.glb: /);
  });

  it('a missing external buffer', () => {
    const d = meshDoc();
    const doc = { ...d.json, buffers: [{ byteLength: 400, uri: 'missing.bin' }] };
    expectError(json(doc), 'nobuf.gltf', /missing\.bin/);
    expectError(packGlb({ ...d.json, buffers: [{ byteLength: 400 }] }, null), 'nobin.glb', /nobin\.glb: .*buffer/i);
  });

  it('bad accessors: no such bufferView, reading past the view, NaN', () => {
    let d = meshDoc();
    d.json.accessors[0].bufferView = 99;
    expectError(d.glb(), 'a.glb', /accessor 0: bufferView 99 does not exist/);
    d = meshDoc();
    d.json.accessors[0].count = 40;
    expectError(d.glb(), 'b.glb', /accessor 0: 40 elements .* need \d+ bytes/);
    d = meshDoc();
    d.json.accessors.push({ bufferView: d.view(new Float32Array([0, NaN, 0, 1, 0, 0, 0, 1, 0])), componentType: 5126, type: 'VEC3', count: 3, min: [0, 0, 0], max: [1, 1, 0] });
    d.json.meshes[1].primitives[0].attributes.POSITION = d.json.accessors.length - 1;
    expectError(d.glb(), 'nan.glb', /POSITION: accessor \d+: element 0 is not finite/);
  });

  it('compressed geometry it cannot decode, and hostile counts', () => {
    let d = meshDoc();
    d.json.extensionsUsed = d.json.extensionsRequired = ['KHR_draco_mesh_compression'];
    expectError(d.glb(), 'draco.glb', /requires KHR_draco_mesh_compression/);
    d = meshDoc();
    d.json.accessors[d.json.meshes[0].primitives[0].targets[0].POSITION].count = 2 ** 30;
    expectError(d.glb(), 'huge.glb', /accessor \d+: (count \d+ is too large|sparse)/);
  });

  it('out-of-range vertex and joint indices, bad skins and node cycles', () => {
    let d = meshDoc();
    d.json.meshes[0].primitives[0].indices = d.accessor(new Uint16Array([0, 1, 9]), 'SCALAR');
    expectError(d.glb(), 'idx.glb', /mesh 0 primitive 0: indices: accessor \d+: index 2 = 9 is out of range of 4 vertices/);
    d = meshDoc();
    d.json.meshes[0].primitives[1].attributes = { ...d.json.meshes[0].primitives[1].attributes };
    d.json.meshes[0].primitives[1].attributes.JOINTS_0 = d.accessor(new Uint8Array(16).fill(7), 'VEC4');
    expectError(d.glb(), 'joint.glb', /mesh 0 primitive 1: JOINTS_0 vertex 0: joint 7 is out of range of the skin's 2 joints/);
    d = meshDoc();
    d.json.skins[0].joints = [2, 40];
    expectError(d.glb(), 'skin.glb', /skin 0: joint node 40 does not exist/);
    d = meshDoc();
    d.json.nodes[3].children = [1];
    expectError(d.glb(), 'cycle.glb', /node \d+ (is part of a cycle|has more than one parent)/);
  });
});
