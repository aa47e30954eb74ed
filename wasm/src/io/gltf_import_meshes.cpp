// glTF mesh nodes to Meshes: primitives of one node are merged (TRIANGLES; strips and fans
// converted), skin weights remapped to skeleton joints, unskinned nodes baked to model space.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include "../core/limits.h"
#include "gltf_accessor.h"
#include "gltf_import_parts.h"
#include "mesh_import_notes.h"
#include "skin_weights.h"

namespace rigless {

namespace {

// A number as written in the file: integers without a fraction.
std::string number(double v) {
  return v == std::floor(v) && std::abs(v) < 1e15 ? std::to_string(static_cast<long long>(v)) : std::to_string(v);
}

using Notes = MeshImportNotes;

// Triangles of one primitive (mode 4, 5 or 6) from its vertex indices; degenerate ones dropped.
void triangulate(int mode, const std::vector<uint32_t>& idx, uint32_t base, std::vector<std::array<uint32_t, 3>>& out) {
  auto push = [&](uint32_t a, uint32_t b, uint32_t c) {
    if (a != b && b != c && a != c) out.push_back({base + a, base + b, base + c});
  };
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    for (size_t i = 0; i + 2 < idx.size(); i += 3) push(idx[i], idx[i + 1], idx[i + 2]);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 0; i + 2 < idx.size(); ++i) push(idx[i], idx[i + 1 + i % 2], idx[i + 2 - i % 2]);
  } else {
    for (size_t i = 1; i + 1 < idx.size(); ++i) push(idx[i], idx[i + 1], idx[0]);
  }
}

int attribute(const tinygltf::Primitive& p, const std::string& name) {
  auto it = p.attributes.find(name);
  return it == p.attributes.end() ? -1 : it->second;
}

struct Primitive {
  std::vector<Vec3> positions, normals;
  std::vector<Eigen::Vector2f> uvs;
  std::vector<std::array<uint16_t, 4>> joints;
  std::vector<std::array<float, 4>> weights;
  std::vector<std::vector<Vec3>> morphs;
  std::vector<uint32_t> indices;
};

std::vector<Vec3> vec3s(const std::vector<double>& v) {
  std::vector<Vec3> out(v.size() / 3);
  for (size_t i = 0; i < out.size(); ++i) out[i] = Vec3(float(v[3 * i]), float(v[3 * i + 1]), float(v[3 * i + 2]));
  return out;
}

// The vertex attributes glTF 2.0 defines (a set index after the underscore) and application
// ones, which start with an underscore.
bool known_attribute(const std::string& name) {
  if (name == "POSITION" || name == "NORMAL" || name == "TANGENT" || (!name.empty() && name[0] == '_')) return true;
  for (const char* prefix : {"TEXCOORD_", "COLOR_", "JOINTS_", "WEIGHTS_"}) {
    const size_t n = std::strlen(prefix);
    if (name.size() > n && name.compare(0, n, prefix) == 0 &&
        name.find_first_not_of("0123456789", n) == std::string::npos)
      return true;
  }
  return false;
}

// Reads one primitive; skin joint values are mapped through `skin_to_joint` (empty: unskinned).
Status read_primitive(const tinygltf::Model& model, const tinygltf::Primitive& p, const std::vector<int>& skin_to_joint,
                      Primitive& out, Notes& notes) {
  // Counts first, so an oversized mesh is refused before anything is read.
  auto count_of = [&](int accessor) {
    return accessor >= 0 && accessor < int(model.accessors.size()) ? uint64_t(model.accessors[accessor].count) : 0;
  };
  Status s = limits::check("POSITION: vertices", count_of(attribute(p, "POSITION")), limits::kVertices);
  if (s && p.indices >= 0) s = limits::check("indices: triangles", count_of(p.indices) / 3, limits::kTriangles);
  if (!s) return s;
  std::vector<double> v;
  s = read_accessor(model, attribute(p, "POSITION"), 3, v, "POSITION");
  if (!s) return s;
  out.positions = vec3s(v);
  const size_t nv = out.positions.size();
  auto same_count = [&](const char* what, size_t count) {
    return count == nv ? Status::success()
                       : Status::error(std::string(what) + " has " + std::to_string(count) + " elements for " +
                                       std::to_string(nv) + " positions");
  };
  // NORMAL and TEXCOORD_0 shape no geometry: one whose accessor does not exist or counts other
  // elements than POSITION is dropped, with a note. A buffer too short for it still fails.
  auto usable = [&](const char* name) {
    const int a = attribute(p, name);
    if (a < 0) return false;
    if (a < int(model.accessors.size()) && model.accessors[a].count == nv) return true;
    ++notes.dangling_attributes;
    return false;
  };
  for (const auto& [name, accessor] : p.attributes) notes.unknown_attributes += !known_attribute(name);
  notes.missing_materials += p.material >= static_cast<int>(model.materials.size());
  if (usable("NORMAL")) {
    if (!(s = read_accessor(model, attribute(p, "NORMAL"), 3, v, "NORMAL"))) return s;
    out.normals = vec3s(v);
  }
  if (usable("TEXCOORD_0")) {
    if (!(s = read_accessor(model, attribute(p, "TEXCOORD_0"), 2, v, "TEXCOORD_0"))) return s;
    out.uvs.resize(nv);
    for (size_t i = 0; i < nv; ++i) out.uvs[i] = Eigen::Vector2f(float(v[2 * i]), float(v[2 * i + 1]));
  }
  if (!skin_to_joint.empty()) {
    std::vector<std::vector<std::pair<float, int>>> influences(nv);
    for (int set = 0; attribute(p, "JOINTS_" + std::to_string(set)) >= 0; ++set) {
      const std::string jn = "JOINTS_" + std::to_string(set), wn = "WEIGHTS_" + std::to_string(set);
      std::vector<double> j, w;
      if (!(s = read_accessor(model, attribute(p, jn), 4, j, jn.c_str()))) return s;
      if (!(s = read_accessor(model, attribute(p, wn), 4, w, wn.c_str()))) return s;
      if (!(s = same_count(jn.c_str(), j.size() / 4)) || !(s = same_count(wn.c_str(), w.size() / 4))) return s;
      for (size_t i = 0; i < nv; ++i)
        for (int k = 0; k < 4; ++k) {
          const double weight = w[4 * i + k], joint = j[4 * i + k];
          if (!(weight > 0)) continue;
          if (joint < 0 || joint >= skin_to_joint.size() || joint != std::floor(joint))
            return Status::error(jn + " vertex " + std::to_string(i) + ": joint " + number(joint) +
                                 " is out of range of the skin's " + std::to_string(skin_to_joint.size()) + " joints");
          const int sj = skin_to_joint[static_cast<size_t>(joint)];
          auto it = std::find_if(influences[i].begin(), influences[i].end(), [&](auto& e) { return e.second == sj; });
          if (it != influences[i].end()) it->first += static_cast<float>(weight);
          else influences[i].push_back({static_cast<float>(weight), sj});
        }
    }
    out.joints.resize(nv);
    out.weights.resize(nv);
    for (size_t i = 0; i < nv; ++i) {
      bool more = false;
      if (!strongest_four(influences[i], out.joints[i], out.weights[i], more)) {
        out.joints[i] = {static_cast<uint16_t>(skin_to_joint[0]), 0, 0, 0};  // unweighted: follow the first joint
        out.weights[i] = {1, 0, 0, 0};
        ++notes.zero_weights;
      }
      notes.extra_influences += more;
    }
  }
  for (size_t t = 0; t < p.targets.size(); ++t) {
    auto it = p.targets[t].find("POSITION");
    if (it == p.targets[t].end()) {
      out.morphs.emplace_back(nv, Vec3::Zero());
      continue;
    }
    const std::string what = "morph target " + std::to_string(t) + " POSITION";
    if (!(s = read_accessor(model, it->second, 3, v, what.c_str()))) return s;
    out.morphs.push_back(vec3s(v));
    if (!(s = same_count(what.c_str(), out.morphs.back().size()))) return s;
  }
  if (p.indices >= 0) {
    int comps = 1;
    if (!(s = read_accessor(model, p.indices, comps, v))) return Status::error("indices: " + s.message);
    if (comps != 1) return Status::error("indices: accessor " + std::to_string(p.indices) + " is not SCALAR");
    out.indices.resize(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      if (v[i] < 0 || v[i] >= static_cast<double>(nv) || v[i] != std::floor(v[i]))
        return Status::error("indices: accessor " + std::to_string(p.indices) + ": index " + std::to_string(i) + " = " +
                             number(v[i]) + " is out of range of " + std::to_string(nv) + " vertices");
      out.indices[i] = static_cast<uint32_t>(v[i]);
    }
  } else {
    out.indices.resize(nv);
    for (size_t i = 0; i < nv; ++i) out.indices[i] = static_cast<uint32_t>(i);
  }
  return Status::success();
}

std::vector<std::string> target_names(const tinygltf::Mesh& mesh, size_t count) {
  std::vector<std::string> names;
  if (mesh.extras.IsObject() && mesh.extras.Has("targetNames")) {
    const tinygltf::Value& v = mesh.extras.Get("targetNames");
    if (v.IsArray() && v.ArrayLen() == count)
      for (size_t i = 0; i < count; ++i)
        names.push_back(v.Get(int(i)).IsString() ? v.Get(int(i)).Get<std::string>() : "");
  }
  names.resize(count);
  for (size_t i = 0; i < count; ++i)
    if (names[i].empty()) names[i] = "target_" + std::to_string(i);
  return names;
}

// Concatenates primitives into one mesh; an attribute some primitive lacks is dropped.
void merge(const std::vector<Primitive>& prims, const std::vector<int>& modes, Mesh& m, Notes& notes) {
  bool normals = true, uvs = true, skin = true;
  size_t morphs = prims.empty() ? 0 : prims[0].morphs.size();
  bool same_morphs = true;
  for (const Primitive& p : prims) {
    normals &= !p.normals.empty() || p.positions.empty();
    uvs &= !p.uvs.empty() || p.positions.empty();
    skin &= !p.joints.empty() || p.positions.empty();
    same_morphs &= p.morphs.size() == morphs;
  }
  if (!same_morphs) morphs = 0, ++notes.dropped_morphs;
  m.morph_targets.resize(morphs);
  for (size_t k = 0; k < prims.size(); ++k) {
    const Primitive& p = prims[k];
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    m.positions.insert(m.positions.end(), p.positions.begin(), p.positions.end());
    if (normals) m.normals.insert(m.normals.end(), p.normals.begin(), p.normals.end());
    if (uvs) m.uvs.insert(m.uvs.end(), p.uvs.begin(), p.uvs.end());
    if (skin) {
      m.skin_joints.insert(m.skin_joints.end(), p.joints.begin(), p.joints.end());
      m.skin_weights.insert(m.skin_weights.end(), p.weights.begin(), p.weights.end());
    }
    for (size_t t = 0; t < morphs; ++t)
      m.morph_targets[t].position_deltas.insert(m.morph_targets[t].position_deltas.end(), p.morphs[t].begin(),
                                                p.morphs[t].end());
    triangulate(modes[k], p.indices, base, m.triangles);
  }
  bool any_normals = false, any_uvs = false;
  for (const Primitive& p : prims) any_normals |= !p.normals.empty(), any_uvs |= !p.uvs.empty();
  notes.mixed_attributes += (any_normals && !normals) + (any_uvs && !uvs);
}

// Unskinned node: positions to model space; rigidly bound to the nearest skeleton joint above it.
void bake(const GltfNodes& nodes, int node, int joint_count, Mesh& m, Notes& notes) {
  const Mat4& world = nodes.world[node];
  const Eigen::Matrix3f linear = world.block<3, 3>(0, 0);
  const Eigen::Matrix3f normal_matrix = linear.inverse().transpose();
  for (Vec3& p : m.positions) p = linear * p + world.block<3, 1>(0, 3);
  for (Vec3& n : m.normals) n = (normal_matrix * n).normalized();
  for (MorphTarget& t : m.morph_targets)
    for (Vec3& d : t.position_deltas) d = linear * d;
  int joint = -1;
  for (int k = node; k >= 0 && joint < 0; k = nodes.parent[k]) joint = nodes.joint_of_node[k];
  Mat4 rest = Mat4::Identity();  // the joint's node's world matrix at rest
  for (size_t i = 0; joint >= 0 && i < nodes.joint_of_node.size(); ++i)
    if (nodes.joint_of_node[i] == joint) rest = nodes.world[i];
  bind_rigidly(joint, rest, joint_count, m, notes);
}

}  // namespace

Status import_gltf_meshes(const tinygltf::Model& model, const GltfNodes& nodes, Asset& asset,
                          std::vector<int>& mesh_of_node) {
  mesh_of_node.assign(model.nodes.size(), -1);
  Notes notes;
  const int nj = asset.skeleton.joint_count();
  for (int ni : nodes.order) {
    const tinygltf::Node& node = model.nodes[ni];
    if (node.mesh < 0) continue;
    const std::string where = "node " + std::to_string(ni);
    if (node.mesh >= static_cast<int>(model.meshes.size()))
      return Status::error(where + ": mesh " + std::to_string(node.mesh) + " does not exist");
    const tinygltf::Mesh& gm = model.meshes[node.mesh];
    // A skinned node needs JOINTS_0 in every primitive; otherwise it is treated as unskinned.
    std::vector<int> skin_to_joint;
    if (node.skin >= 0) {
      if (node.skin >= static_cast<int>(model.skins.size()))
        return Status::error(where + ": skin " + std::to_string(node.skin) + " does not exist");
      bool all = true;
      for (const tinygltf::Primitive& p : gm.primitives) all &= attribute(p, "JOINTS_0") >= 0;
      if (all)
        for (int j : model.skins[node.skin].joints) skin_to_joint.push_back(nodes.joint_of_node[j]);
    }
    std::vector<Primitive> prims;
    std::vector<int> modes;
    for (size_t pi = 0; pi < gm.primitives.size(); ++pi) {
      const tinygltf::Primitive& p = gm.primitives[pi];
      const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        ++notes.skipped_primitives;
        continue;
      }
      Primitive prim;
      Status s = read_primitive(model, p, skin_to_joint, prim, notes);
      if (!s)
        return Status::error("mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(pi) + ": " +
                             s.message);
      prims.push_back(std::move(prim));
      modes.push_back(mode);
    }
    Mesh m;
    m.name = !gm.name.empty() ? gm.name : !node.name.empty() ? node.name : "mesh_" + std::to_string(node.mesh);
    merge(prims, modes, m, notes);
    if (m.positions.empty()) continue;
    const std::vector<std::string> names = target_names(gm, m.morph_targets.size());
    for (size_t t = 0; t < names.size(); ++t) m.morph_targets[t].name = names[t];
    if (m.skinned()) {
      // Inverse bind matrices per skeleton joint; joints outside this skin keep identity.
      const tinygltf::Skin& skin = model.skins[node.skin];
      m.inverse_bind.assign(nj, Mat4::Identity());
      if (skin.inverseBindMatrices >= 0) {
        std::vector<double> v;
        Status s = read_accessor(model, skin.inverseBindMatrices, 16, v, "inverseBindMatrices");
        if (!s) return Status::error("skin " + std::to_string(node.skin) + ": " + s.message);
        if (v.size() / 16 < skin.joints.size())
          return Status::error("skin " + std::to_string(node.skin) + ": " + std::to_string(v.size() / 16) +
                               " inverse bind matrices for " + std::to_string(skin.joints.size()) + " joints");
        for (size_t k = 0; k < skin.joints.size(); ++k)
          for (int e = 0; e < 16; ++e) m.inverse_bind[skin_to_joint[k]](e % 4, e / 4) = float(v[16 * k + e]);
      }
    } else {
      bake(nodes, ni, nj, m, notes);
    }
    mesh_of_node[ni] = static_cast<int>(asset.meshes.size());
    asset.meshes.push_back(std::move(m));
  }
  append_mesh_notes(notes, asset.notes);
  return Status::success();
}

}  // namespace rigless
