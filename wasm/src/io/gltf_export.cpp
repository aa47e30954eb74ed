// GLB export: skeleton joints as nodes (rest TRS), one skin per skinned mesh, clips as
// animations (time = frame / fps; morph weights as a LINEAR "weights" channel on the mesh node), meshes with min/max on every POSITION accessor. Written to
// pass the Khronos validator without errors.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>

#include <tiny_gltf.h>

#include "../core/fk.h"
#include "gltf.h"

namespace rigless {

namespace {

// Appends arrays to the one binary buffer, each in its own 4-byte aligned buffer view.
struct GlbBuilder {
  tinygltf::Model model;
  std::vector<unsigned char> bin;
  std::vector<std::vector<float>> skin_matrices;  // per skin, to share identical ones

  int view(const void* data, size_t bytes, int target) {
    bin.resize((bin.size() + 3) & ~size_t(3), 0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = bin.size();
    v.byteLength = bytes;
    v.target = target;
    const unsigned char* p = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), p, p + bytes);
    model.bufferViews.push_back(v);
    return static_cast<int>(model.bufferViews.size()) - 1;
  }

  // #count by #components floats; min/max per component when `bounds` (required for POSITION).
  int floats(const std::vector<float>& v, int type, int components, bool bounds, int target = 0) {
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * sizeof(float), target);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = type;
    a.count = v.size() / components;
    if (bounds) {
      a.minValues.assign(components, INFINITY);
      a.maxValues.assign(components, -INFINITY);
      for (size_t i = 0; i < v.size(); ++i) {
        a.minValues[i % components] = std::min<double>(a.minValues[i % components], v[i]);
        a.maxValues[i % components] = std::max<double>(a.maxValues[i % components], v[i]);
      }
    }
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size()) - 1;
  }

  template <typename T>
  int integers(const std::vector<T>& v, int component_type, int type, int components, int target) {
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * sizeof(T), target);
    a.componentType = component_type;
    a.type = type;
    a.count = v.size() / components;
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size()) - 1;
  }
};

std::vector<double> quat_xyzw(const Quat& q) {
  const Eigen::Quaterniond d = q.cast<double>().normalized();
  return {d.x(), d.y(), d.z(), d.w()};
}

void add_joint_nodes(const Skeleton& sk, GlbBuilder& b) {
  for (int j = 0; j < sk.joint_count(); ++j) {
    tinygltf::Node n;
    n.name = sk.names[j];
    const Transform& t = sk.rest_local[j];
    if (t.translation != Vec3::Zero()) n.translation = {t.translation.x(), t.translation.y(), t.translation.z()};
    if (t.rotation.coeffs() != Quat::Identity().coeffs()) n.rotation = quat_xyzw(t.rotation);
    if (t.scale != Vec3::Ones()) n.scale = {t.scale.x(), t.scale.y(), t.scale.z()};
    b.model.nodes.push_back(n);
  }
  for (int j = 0; j < sk.joint_count(); ++j)
    if (sk.parents[j] >= 0) b.model.nodes[sk.parents[j]].children.push_back(j);
}

// Skin data as the validator wants it: weights summing to 1, no repeated joint with weight,
// joint 0 where the weight is 0.
void clean_influences(std::array<uint16_t, 4> joints, std::array<float, 4> weights, uint16_t* out_j, float* out_w) {
  for (int k = 0; k < 4; ++k) {
    if (!(weights[k] > 0)) weights[k] = 0;
    for (int m = 0; m < k; ++m)
      if (weights[k] > 0 && weights[m] > 0 && joints[m] == joints[k]) weights[m] += weights[k], weights[k] = 0;
  }
  double sum = 0;
  for (float w : weights) sum += w;
  int largest = 0;
  for (int k = 0; k < 4; ++k) {
    out_w[k] = sum > 0 ? static_cast<float>(weights[k] / sum) : (k == 0 ? 1.0f : 0.0f);
    out_j[k] = out_w[k] > 0 ? joints[k] : 0;
    if (out_w[k] > out_w[largest]) largest = k;
  }
  float rest = 1.0f;  // put the float rounding on the largest weight so the sum is 1
  for (int k = 0; k < 4; ++k)
    if (k != largest) rest -= out_w[k];
  out_w[largest] = rest;
}

// A skin over every joint (skin joint j = skeleton joint j) with the mesh's inverse bind
// matrices, or the rest pose's when it has none; identical skins are shared.
Status add_skin(const Skeleton& sk, const Mesh* m, const std::vector<Mat4>& model_rest, GlbBuilder& b, int& skin) {
  const int nj = sk.joint_count();
  const bool own = m && static_cast<int>(m->inverse_bind.size()) == nj;
  std::vector<float> ibm;
  for (int j = 0; j < nj; ++j) {
    const Mat4 inv = own ? m->inverse_bind[j] : Mat4(model_rest[j].inverse());
    if (!inv.allFinite()) return Status::error("joint '" + sk.names[j] + "' has no invertible bind matrix");
    ibm.insert(ibm.end(), inv.data(), inv.data() + 16);
  }
  for (size_t k = 0; k < b.skin_matrices.size(); ++k)
    if (b.skin_matrices[k] == ibm) {
      skin = static_cast<int>(k);
      return Status::success();
    }
  tinygltf::Skin s;
  s.name = b.model.skins.empty() ? "skeleton" : "skeleton_" + std::to_string(b.model.skins.size());
  s.inverseBindMatrices = b.floats(ibm, TINYGLTF_TYPE_MAT4, 16, false);
  for (int j = 0; j < nj; ++j) s.joints.push_back(j);
  b.model.skins.push_back(s);
  b.skin_matrices.push_back(std::move(ibm));
  skin = static_cast<int>(b.model.skins.size()) - 1;
  return Status::success();
}

Status add_mesh(const Asset& asset, const Mesh& m, const std::vector<Mat4>& model_rest, GlbBuilder& b) {
  const int nv = m.vertex_count();
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  std::vector<float> v;
  for (const Vec3& p : m.positions) v.insert(v.end(), {p.x(), p.y(), p.z()});
  prim.attributes["POSITION"] = b.floats(v, TINYGLTF_TYPE_VEC3, 3, true, TINYGLTF_TARGET_ARRAY_BUFFER);
  if (!m.normals.empty()) {
    v.clear();
    for (const Vec3& n : m.normals) {
      const Eigen::Vector3d d = n.cast<double>();
      const Vec3 u = d.allFinite() && d.norm() > 1e-12 ? Vec3(d.normalized().cast<float>()) : Vec3::UnitY();
      v.insert(v.end(), {u.x(), u.y(), u.z()});
    }
    prim.attributes["NORMAL"] = b.floats(v, TINYGLTF_TYPE_VEC3, 3, false, TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  if (!m.uvs.empty()) {
    v.clear();
    for (const Eigen::Vector2f& t : m.uvs)
      v.insert(v.end(), {std::isfinite(t.x()) ? t.x() : 0.0f, std::isfinite(t.y()) ? t.y() : 0.0f});
    prim.attributes["TEXCOORD_0"] = b.floats(v, TINYGLTF_TYPE_VEC2, 2, false, TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  int skin = -1;
  if (m.skinned()) {
    std::vector<uint16_t> joints(static_cast<size_t>(nv) * 4);
    std::vector<float> weights(static_cast<size_t>(nv) * 4);
    for (int i = 0; i < nv; ++i) clean_influences(m.skin_joints[i], m.skin_weights[i], &joints[4 * i], &weights[4 * i]);
    prim.attributes["JOINTS_0"] =
        b.integers(joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, 4, TINYGLTF_TARGET_ARRAY_BUFFER);
    prim.attributes["WEIGHTS_0"] = b.floats(weights, TINYGLTF_TYPE_VEC4, 4, false, TINYGLTF_TARGET_ARRAY_BUFFER);
    Status st = add_skin(asset.skeleton, &m, model_rest, b, skin);
    if (!st) return Status::error("mesh '" + m.name + "': " + st.message);
  }
  std::vector<uint32_t> indices;
  for (const auto& t : m.triangles) indices.insert(indices.end(), t.begin(), t.end());
  prim.indices = b.integers(indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, 1,
                            TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  tinygltf::Mesh gm;
  gm.name = m.name;
  tinygltf::Value::Array names;
  for (const MorphTarget& t : m.morph_targets) {
    v.clear();
    for (const Vec3& d : t.position_deltas) v.insert(v.end(), {d.x(), d.y(), d.z()});
    prim.targets.push_back({{"POSITION", b.floats(v, TINYGLTF_TYPE_VEC3, 3, true, TINYGLTF_TARGET_ARRAY_BUFFER)}});
    names.push_back(tinygltf::Value(t.name));
    gm.weights.push_back(0.0);
  }
  if (!names.empty()) gm.extras = tinygltf::Value(tinygltf::Value::Object{{"targetNames", tinygltf::Value(names)}});
  gm.primitives.push_back(prim);
  b.model.meshes.push_back(gm);
  tinygltf::Node node;
  node.name = m.name;
  node.mesh = static_cast<int>(b.model.meshes.size()) - 1;
  node.skin = skin;
  b.model.nodes.push_back(node);
  b.model.scenes[0].nodes.push_back(static_cast<int>(b.model.nodes.size()) - 1);
  return Status::success();
}

// `mesh_node`: #meshes node written for each asset mesh, -1 when the mesh was not written.
void add_clip(const Skeleton& sk, const Clip& c, const std::vector<int>& mesh_node, GlbBuilder& b) {
  if (c.frame_count == 0) return;
  tinygltf::Animation anim;
  anim.name = c.name;
  std::vector<float> times(c.frame_count);
  for (int f = 0; f < c.frame_count; ++f) times[f] = static_cast<float>(f / static_cast<double>(c.fps));
  const int input = b.floats(times, TINYGLTF_TYPE_SCALAR, 1, true);  // min/max required on inputs
  auto channel = [&](int joint, const char* path, const std::vector<float>& values, int type, int components) {
    tinygltf::AnimationSampler s;
    s.input = input;
    s.output = b.floats(values, type, components, false);
    s.interpolation = "LINEAR";
    anim.samplers.push_back(s);
    tinygltf::AnimationChannel ch;
    ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
    ch.target_node = joint;
    ch.target_path = path;
    anim.channels.push_back(ch);
  };
  for (int j = 0; j < sk.joint_count(); ++j) {
    // Rotation always (so every clip keeps its duration); translation and scale only when they
    // leave the rest value, since unkeyed channels import as rest.
    std::vector<float> r, t, s;
    bool moves = false, scales = false;
    Eigen::Quaterniond prev = Eigen::Quaterniond::Identity();
    for (int f = 0; f < c.frame_count; ++f) {
      const Transform& x = c.at(f, j);
      Eigen::Quaterniond q = x.rotation.cast<double>().normalized();
      if (f > 0 && q.dot(prev) < 0) q.coeffs() = -q.coeffs();  // same hemisphere: naive lerp stays short
      prev = q;
      r.insert(r.end(), {float(q.x()), float(q.y()), float(q.z()), float(q.w())});
      t.insert(t.end(), {x.translation.x(), x.translation.y(), x.translation.z()});
      s.insert(s.end(), {x.scale.x(), x.scale.y(), x.scale.z()});
      moves |= x.translation != sk.rest_local[j].translation;
      scales |= x.scale != sk.rest_local[j].scale;
    }
    channel(j, "rotation", r, TINYGLTF_TYPE_VEC4, 4);
    if (moves) channel(j, "translation", t, TINYGLTF_TYPE_VEC3, 3);
    if (scales) channel(j, "scale", s, TINYGLTF_TYPE_VEC3, 3);
  }
  for (const MorphWeights& w : c.morph_weights)  // output count = keys * targets (glTF 2.0, 3.11)
    if (w.target_count > 0 && mesh_node[w.mesh] >= 0)
      channel(mesh_node[w.mesh], "weights", w.weights, TINYGLTF_TYPE_SCALAR, 1);
  if (!anim.channels.empty()) b.model.animations.push_back(anim);
}

}  // namespace

Status export_glb(const Asset& asset, int clip_index, std::vector<uint8_t>& out) {
  out.clear();
  Status s = asset.validate();
  if (!s) return Status::error("cannot write GLB: " + s.message);
  if (clip_index < -1 || clip_index >= static_cast<int>(asset.clips.size()))
    return Status::error("cannot write GLB: clip " + std::to_string(clip_index) + " does not exist (the asset has " +
                         std::to_string(asset.clips.size()) + ")");
  const Skeleton& sk = asset.skeleton;
  GlbBuilder b;
  b.model.asset.version = "2.0";
  b.model.asset.generator = "Rigless";
  b.model.scenes.resize(1);
  b.model.defaultScene = 0;
  add_joint_nodes(sk, b);
  std::vector<int> roots;
  for (int j = 0; j < sk.joint_count(); ++j)
    if (sk.parents[j] < 0) roots.push_back(j);
  if (roots.size() > 1) {
    // The skin's joints need one common root: hang the skeleton under a plain node.
    tinygltf::Node top;
    top.name = "rigless_root";
    top.children = roots;
    b.model.nodes.push_back(top);
    roots = {static_cast<int>(b.model.nodes.size()) - 1};
  }
  b.model.scenes[0].nodes = roots;

  std::vector<Mat4> model_rest;
  local_to_model(sk, sk.rest_local, model_rest);
  std::vector<int> mesh_node(asset.meshes.size(), -1);
  for (size_t i = 0; i < asset.meshes.size(); ++i) {
    const Mesh& m = asset.meshes[i];
    if (m.vertex_count() == 0 || m.triangle_count() == 0) continue;
    s = add_mesh(asset, m, model_rest, b);
    if (!s) return Status::error("cannot write GLB: " + s.message);
    mesh_node[i] = static_cast<int>(b.model.nodes.size()) - 1;
  }
  // Even without a skinned mesh the joints get a skin, so viewers (three.js) see them as bones.
  if (sk.joint_count() > 0 && b.model.skins.empty()) {
    int skin = -1;
    s = add_skin(sk, nullptr, model_rest, b, skin);
    if (!s) return Status::error("cannot write GLB: " + s.message);
  }
  for (int c = 0; c < static_cast<int>(asset.clips.size()); ++c)
    if (clip_index < 0 || c == clip_index) add_clip(sk, asset.clips[c], mesh_node, b);
  if (b.model.nodes.empty()) return Status::error("cannot write GLB: nothing to write (no joint and no mesh)");

  tinygltf::Buffer buffer;
  buffer.data = std::move(b.bin);
  b.model.buffers.push_back(std::move(buffer));
  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&b.model, stream, false, true))
    return Status::error("cannot write GLB: tinygltf failed to serialise the model");
  const std::string bytes = stream.str();
  out.assign(bytes.begin(), bytes.end());
  return Status::success();
}

}  // namespace rigless
