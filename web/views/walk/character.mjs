// three.js objects for one asset of the core: skinned (or static) meshes and skeleton lines.
// The pose always comes from the core: asset.modelMatrices() is written into the bones'
// matrixWorld as it is, so there is no second forward kinematics in JS.
import * as THREE from 'three';

const MESH_COLOR = 0xb8c4d6;
const BONE_COLOR = 0xffa640;

function buildGeometry(m) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(m.positions, 3));
  g.setIndex(new THREE.BufferAttribute(m.indices, 1));
  if (m.normals) g.setAttribute('normal', new THREE.BufferAttribute(m.normals, 3));
  else g.computeVertexNormals(); // display only: the page needs some normals to shade
  if (m.uvs) g.setAttribute('uv', new THREE.BufferAttribute(m.uvs, 2));
  return g;
}

export class Character {
  /** asset: an Asset of wasm/js/core.mjs. */
  constructor(asset) {
    this.asset = asset;
    this.info = asset.info;
    this.group = new THREE.Group();
    this.group.name = 'character';
    const jointCount = this.info.jointNames.length;
    this.animated = this.info.clips.length > 0 && jointCount > 0;
    // Bones stay out of the scene graph and never recompute their matrices: each holds the
    // model-space matrix of its joint (the character sits at the world origin, model = world).
    this.bones = this.info.jointNames.map((name) => {
      const b = new THREE.Bone();
      b.name = name;
      b.matrixAutoUpdate = false;
      b.matrixWorldAutoUpdate = false;
      return b;
    });
    this.meshes = new THREE.Group();
    this.group.add(this.meshes);
    for (let i = 0; i < this.info.meshes.length; ++i) this.meshes.add(this.#buildMesh(asset.mesh(i)));
    this.skeleton = this.#buildSkeletonLines();
    if (this.skeleton) this.group.add(this.skeleton);
    this.clip = 0;
    this.frame = 0;
    this.jointsModel = null; // Float32Array #J*3, model-space joint positions of the shown pose
  }

  #buildMesh(m) {
    const geometry = buildGeometry(m);
    const material = new THREE.MeshStandardMaterial({ color: MESH_COLOR, roughness: 0.65, metalness: 0.05, side: THREE.DoubleSide });
    const skinned = this.animated && m.skinJoints && m.skinWeights && m.inverseBind;
    if (!skinned) {
      const mesh = new THREE.Mesh(geometry, material);
      mesh.name = m.name;
      return mesh;
    }
    geometry.setAttribute('skinIndex', new THREE.BufferAttribute(m.skinJoints, 4));
    geometry.setAttribute('skinWeight', new THREE.BufferAttribute(m.skinWeights, 4));
    const inverses = this.bones.map((_, j) => new THREE.Matrix4().fromArray(m.inverseBind, j * 16));
    const mesh = new THREE.SkinnedMesh(geometry, material);
    mesh.name = m.name;
    mesh.frustumCulled = false; // its bounds move with the pose; the geometry's bind-pose bounds would cull it
    mesh.bind(new THREE.Skeleton(this.bones, inverses), new THREE.Matrix4());
    return mesh;
  }

  #buildSkeletonLines() {
    const parents = this.info.parents;
    const pairs = [];
    parents.forEach((p, j) => p >= 0 && pairs.push(p, j));
    if (!this.animated || !parents.length) return null;
    const group = new THREE.Group();
    group.name = 'skeleton';
    group.renderOrder = 10;
    const lineGeometry = new THREE.BufferGeometry();
    lineGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(pairs.length * 3), 3));
    const onTop = { color: BONE_COLOR, depthTest: false, transparent: true };
    const lines = new THREE.LineSegments(lineGeometry, new THREE.LineBasicMaterial(onTop));
    const pointGeometry = new THREE.BufferGeometry();
    pointGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(parents.length * 3), 3));
    const points = new THREE.Points(pointGeometry, new THREE.PointsMaterial({ ...onTop, size: 5, sizeAttenuation: false }));
    for (const o of [lines, points]) {
      o.frustumCulled = false;
      o.renderOrder = 10;
      group.add(o);
    }
    this.pairs = pairs;
    return group;
  }

  get clipInfo() {
    return this.info.clips[this.clip] ?? null;
  }

  /** Shows clip `clip` at (fractional) frame `frame`: one call into the core, then copies. */
  setPose(clip, frame) {
    this.clip = clip;
    this.frame = frame;
    if (!this.animated) return;
    const model = this.asset.modelMatrices(clip, frame); // #J*16 column-major, model space
    if (!model) return;
    const J = this.bones.length;
    const joints = this.jointsModel ?? new Float32Array(J * 3);
    for (let j = 0; j < J; ++j) {
      const b = this.bones[j];
      b.matrixWorld.fromArray(model, j * 16);
      joints[j * 3] = model[j * 16 + 12];
      joints[j * 3 + 1] = model[j * 16 + 13];
      joints[j * 3 + 2] = model[j * 16 + 14];
    }
    this.jointsModel = joints;
    if (this.skeleton) {
      const [lines, points] = this.skeleton.children;
      const lp = lines.geometry.attributes.position;
      this.pairs.forEach((j, k) => lp.array.set(joints.subarray(j * 3, j * 3 + 3), k * 3));
      lp.needsUpdate = true;
      points.geometry.attributes.position.array.set(joints);
      points.geometry.attributes.position.needsUpdate = true;
    }
  }

  /** Model-space root joint position of the shown pose, or null for a static mesh. */
  rootPosition() {
    return this.jointsModel ? new THREE.Vector3().fromArray(this.jointsModel, 0) : null;
  }

  /** World-space bounds of what is shown: posed joints (padded) or the static meshes. */
  bounds() {
    const box = new THREE.Box3();
    if (this.jointsModel) {
      for (let i = 0; i < this.jointsModel.length; i += 3) box.expandByPoint(new THREE.Vector3().fromArray(this.jointsModel, i));
      const pad = Math.max(box.max.y - box.min.y, 1e-3) * 0.2; // the skin lies outside the joints
      box.expandByScalar(pad);
    } else {
      box.setFromObject(this.meshes);
    }
    return box;
  }

  /** Height of the figure in its units: the core's rest-pose figure height, else the meshes' extent. */
  height() {
    if (this.info.figureHeight > 0) return this.info.figureHeight;
    const size = new THREE.Box3().setFromObject(this.meshes).getSize(new THREE.Vector3());
    return Math.max(size.x, size.y, size.z) || 1;
  }

  setVisible({ mesh, skeleton }) {
    this.meshes.visible = mesh;
    if (this.skeleton) this.skeleton.visible = skeleton;
  }

  dispose() {
    this.group.traverse((o) => {
      o.geometry?.dispose();
      o.material?.dispose();
      for (const m of [o.userData.solid, o.userData.ghost]) if (m !== o.material) m?.dispose(); // ghost.mjs's
      if (o.isSkinnedMesh) o.skeleton.dispose();
    });
    this.asset.dispose();
  }
}
