// glTF import, top level: parse with tinygltf, walk the node graph, build the skeleton (skin
// joints plus their ancestors, so world transforms stay exact), then clips and meshes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "../core/fk.h"
#include "../core/limits.h"
#include "gltf.h"
#include "gltf_import_parts.h"

namespace rigless {

namespace {

// Images are not needed for animation; accept them undecoded.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}
// A byte array carries no folder: external files cannot be resolved, so refuse them by name.
bool no_file(const std::string&, void*) { return false; }
std::string same_path(const std::string& path, void*) { return path; }
bool no_read(std::vector<unsigned char>*, std::string* err, const std::string& path, void*) {
  if (err) *err = "external file '" + path + "' cannot be read";
  return false;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  std::replace(s.begin(), s.end(), '\n', ';');
  return s;
}

Status parse(const std::vector<uint8_t>& bytes, tinygltf::Model& model, std::vector<std::string>& notes) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  loader.SetFsCallbacks({no_file, same_path, no_read, nullptr, nullptr});
  std::string err, warn;
  bool ok;
  if (bytes.size() > 0xFFFFFFF0u) return Status::error("file is larger than 4 GB");
  const unsigned size = static_cast<unsigned>(bytes.size());
  if (bytes.size() >= 4 && bytes[0] == 'g' && bytes[1] == 'l' && bytes[2] == 'T' && bytes[3] == 'F') {
    ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size, "");
  } else {
    ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()), size, "");
  }
  if (!ok) return Status::error(trim(err.empty() ? "tinygltf could not parse the file" : err));
  if (!warn.empty()) notes.push_back("glTF reader: " + trim(warn));
  // Compressed geometry would read as zeros: refuse it. Quantized accessors are plain normalized
  // integers; material and texture extensions do not matter here.
  for (const std::string& ext : model.extensionsRequired)
    if (ext == "KHR_draco_mesh_compression" || ext == "EXT_meshopt_compression" || ext == "KHR_meshopt_compression")
      return Status::error("the file requires " + ext + ", which Rigless cannot decode");
  return Status::success();
}

// Parent of every node; rejects bad child indices, shared children and cycles.
Status node_parents(const tinygltf::Model& model, std::vector<int>& parent) {
  const int n = static_cast<int>(model.nodes.size());
  parent.assign(n, -1);
  for (int i = 0; i < n; ++i)
    for (int c : model.nodes[i].children) {
      if (c < 0 || c >= n)
        return Status::error("node " + std::to_string(i) + ": child " + std::to_string(c) + " does not exist");
      if (parent[c] != -1 || c == i) return Status::error("node " + std::to_string(c) + " has more than one parent");
      parent[c] = i;
    }
  for (int i = 0; i < n; ++i) {  // a cycle never reaches a root within n steps
    int k = i, steps = 0;
    while (k >= 0 && steps <= n) k = parent[k], ++steps;
    if (k >= 0) return Status::error("node " + std::to_string(i) + " is part of a cycle");
  }
  return Status::success();
}

// Parents-first order: the default scene's roots first, then any other root (nodes that only
// skins or animations reach).
std::vector<int> parents_first(const tinygltf::Model& model, const std::vector<int>& parent) {
  std::vector<int> roots;
  const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
  if (scene < static_cast<int>(model.scenes.size()))
    for (int r : model.scenes[scene].nodes)
      if (r >= 0 && r < static_cast<int>(parent.size()) && parent[r] == -1) roots.push_back(r);
  for (int i = 0; i < static_cast<int>(parent.size()); ++i)
    if (parent[i] == -1 && std::find(roots.begin(), roots.end(), i) == roots.end()) roots.push_back(i);
  std::vector<int> order, stack(roots.rbegin(), roots.rend());
  std::vector<bool> seen(parent.size(), false);
  while (!stack.empty()) {
    const int k = stack.back();
    stack.pop_back();
    if (seen[k]) continue;
    seen[k] = true;
    order.push_back(k);
    const std::vector<int>& ch = model.nodes[k].children;
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
  }
  return order;
}

Status build_skeleton(const tinygltf::Model& model, GltfNodes& nodes, Asset& asset) {
  const int n = static_cast<int>(model.nodes.size());
  std::vector<bool> wanted(n, false), in_skin(n, false);
  for (size_t s = 0; s < model.skins.size(); ++s)
    for (int j : model.skins[s].joints) {
      if (j < 0 || j >= n)
        return Status::error("skin " + std::to_string(s) + ": joint node " + std::to_string(j) + " does not exist");
      wanted[j] = in_skin[j] = true;
    }
  if (model.skins.empty())
    for (const tinygltf::Animation& a : model.animations)
      for (const tinygltf::AnimationChannel& c : a.channels)
        if (c.target_node >= 0 && c.target_node < n && c.target_path != "weights") wanted[c.target_node] = true;
  for (int i = 0; i < n; ++i)
    if (wanted[i])
      for (int k = nodes.parent[i]; k >= 0 && !wanted[k]; k = nodes.parent[k]) wanted[k] = true;
  Status st = limits::check("skeleton joints", std::count(wanted.begin(), wanted.end(), true), limits::kJoints);
  if (!st) return st;

  Skeleton& sk = asset.skeleton;
  std::set<std::string> used;
  for (int i = 0; i < n; ++i)
    if (!model.nodes[i].name.empty()) used.insert(model.nodes[i].name);
  std::set<std::string> taken;
  int unnamed = 0, renamed = 0;
  nodes.joint_of_node.assign(n, -1);
  for (int i : nodes.order) {
    if (!wanted[i]) continue;
    std::string name = model.nodes[i].name;
    if (name.empty()) {
      name = "node_" + std::to_string(i);
      ++unnamed;
    }
    if (taken.count(name)) {
      name += "_" + std::to_string(i);
      ++renamed;
    }
    while (taken.count(name) || (name != model.nodes[i].name && used.count(name))) name += "_";
    taken.insert(name);
    nodes.joint_of_node[i] = sk.joint_count();
    sk.names.push_back(name);
    sk.parents.push_back(nodes.parent[i] >= 0 ? nodes.joint_of_node[nodes.parent[i]] : -1);
    sk.rest_local.push_back(nodes.local[i]);
  }
  if (unnamed) asset.notes.push_back(std::to_string(unnamed) + " unnamed joint node(s) named node_<index>");
  if (renamed) asset.notes.push_back(std::to_string(renamed) + " duplicate joint name(s) got a _<node index> suffix");
  std::string ancestors;
  for (int i : nodes.order)
    if (wanted[i] && !in_skin[i]) ancestors += (ancestors.empty() ? "" : ", ") + sk.names[nodes.joint_of_node[i]];
  if (!model.skins.empty() && !ancestors.empty())
    asset.notes.push_back("non-joint ancestor node(s) became joints so world transforms stay exact: " + ancestors);
  if (model.skins.empty() && sk.joint_count() > 0)
    asset.notes.push_back("no skin: the skeleton is the animated nodes and their ancestors");
  return Status::success();
}

}  // namespace

Transform gltf_node_local(const tinygltf::Node& node, bool& sheared) {
  Transform t;
  if (node.matrix.size() == 16) {
    Eigen::Matrix4d m;
    for (int k = 0; k < 16; ++k) m(k % 4, k / 4) = node.matrix[k];  // column-major
    Eigen::Matrix3d a = m.block<3, 3>(0, 0);
    Eigen::Vector3d s(a.col(0).norm(), a.col(1).norm(), a.col(2).norm());
    if (a.determinant() < 0) s.x() = -s.x();
    Eigen::Matrix3d r = a;
    for (int c = 0; c < 3; ++c)
      if (s(c) != 0) r.col(c) /= s(c);
    const Eigen::Quaterniond q(r);
    t.translation = m.block<3, 1>(0, 3).cast<float>();
    t.rotation = q.normalized().cast<float>();
    t.scale = s.cast<float>();
    const Eigen::Matrix3d back = q.normalized().toRotationMatrix() * s.asDiagonal();
    sheared = (back - a).cwiseAbs().maxCoeff() > 1e-4 * std::max(1.0, a.cwiseAbs().maxCoeff());
    return t;
  }
  sheared = false;
  if (node.translation.size() == 3)
    t.translation = Vec3(float(node.translation[0]), float(node.translation[1]), float(node.translation[2]));
  if (node.rotation.size() == 4) {
    Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    t.rotation = q.norm() > 0 ? q.normalized().cast<float>() : Quat::Identity();
  }
  if (node.scale.size() == 3) t.scale = Vec3(float(node.scale[0]), float(node.scale[1]), float(node.scale[2]));
  return t;
}

Status import_gltf(const std::vector<uint8_t>& bytes, Asset& out) {
  out = Asset{};
  tinygltf::Model model;
  Status s = parse(bytes, model, out.notes);
  if (!s) return s;
  out.source_format = bytes.size() >= 4 && bytes[0] == 'g' && bytes[1] == 'l' ? "glb" : "gltf";

  GltfNodes nodes;
  s = node_parents(model, nodes.parent);
  if (!s) return s;
  nodes.order = parents_first(model, nodes.parent);
  const size_t n = model.nodes.size();
  nodes.local.resize(n);
  nodes.world.resize(n);
  int sheared = 0;
  for (int i : nodes.order) {
    bool sh = false;
    nodes.local[i] = gltf_node_local(model.nodes[i], sh);
    sheared += sh;
    if (!nodes.local[i].translation.allFinite() || !nodes.local[i].scale.allFinite())
      return Status::error("node " + std::to_string(i) + ": transform is not finite");
    const int p = nodes.parent[i];
    nodes.world[i] = p < 0 ? nodes.local[i].matrix() : Mat4(nodes.world[p] * nodes.local[i].matrix());
  }
  if (sheared) out.notes.push_back(std::to_string(sheared) + " node matrix(es) with shear were reduced to TRS");

  s = build_skeleton(model, nodes, out);
  if (!s) return s;
  std::vector<int> mesh_of_node;
  s = import_gltf_meshes(model, nodes, out, mesh_of_node);
  if (!s) return s;
  s = import_gltf_clips(model, nodes, mesh_of_node, out);  // after meshes: weights channels name them
  if (!s) return s;

  // glTF is metres by definition; only say so when the figure's size suggests another unit.
  float height = 0;
  if (!out.meshes.empty()) {
    float lo = INFINITY, hi = -INFINITY;
    for (const Mesh& m : out.meshes)
      for (const Vec3& p : m.positions) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
    if (hi > lo) height = hi - lo;
  } else if (out.skeleton.joint_count() > 0) {
    height = rest_height(out.skeleton);
  }
  if (height > 5.0f || (height > 0 && height < 0.05f)) {
    char text[128];
    std::snprintf(text, sizeof text, "figure is %.3g units tall: the file is probably not in metres", height);
    out.notes.push_back(std::string(text) + " (glTF says metres, so nothing was rescaled)");
  }
  return Status::success();
}

}  // namespace rigless
