// FBX mesh nodes to Meshes: polygons triangulated by ufbx, one vertex per distinct (position,
// normal, UV) corner, positions baked to model space; skin clusters to four weights per vertex
// with their bind matrices; blend-shape channels to morph targets.
#include <algorithm>
#include <map>
#include <string>

#include "../core/limits.h"
#include "fbx_import_parts.h"
#include "mesh_import_notes.h"
#include "skin_weights.h"

namespace rigless {

namespace {

using Notes = MeshImportNotes;

Vec3 vec3(const ufbx_vec3& v) { return Vec3(float(v.x), float(v.y), float(v.z)); }

// The corners' vertices: file vertex, normal and UV index (-1: none) -> mesh vertex.
using CornerKey = std::array<int64_t, 3>;

int64_t attribute_index(bool kept, const ufbx_uint32_list& indices, size_t corner) {
  return kept ? int64_t(indices.data[corner]) : -1;
}

// The file is loaded with UFBX_INDEX_ERROR_HANDLING_NO_INDEX: an index past its values reads as
// UFBX_NO_INDEX. True when every corner of the attribute has a value.
bool every_corner_indexed(const ufbx_uint32_list& indices) {
  for (size_t i = 0; i < indices.count; ++i)
    if (indices.data[i] == UFBX_NO_INDEX) return false;
  return true;
}

// Skin weights of each mesh vertex from its file vertex; joints outside the skin keep identity
// inverse bind matrices.
void skin(const ufbx_skin_deformer& deformer, const FbxJoints& joints, const Eigen::Matrix4d& geometry_to_model,
          const std::vector<uint32_t>& file_vertex, int joint_count, Mesh& m, Notes& notes) {
  std::vector<int> joint_of_cluster(deformer.clusters.count, -1);
  m.inverse_bind.assign(joint_count, Mat4::Identity());
  const Eigen::Matrix4d model_to_geometry = geometry_to_model.inverse();
  for (size_t c = 0; c < deformer.clusters.count; ++c) {
    const ufbx_skin_cluster* cluster = deformer.clusters.data[c];
    if (!cluster->bone_node) continue;
    const int j = joints.joint_of_node[cluster->bone_node->typed_id];
    joint_of_cluster[c] = j;
    m.inverse_bind[j] = (fbx_matrix(cluster->geometry_to_bone).cast<double>() * model_to_geometry).cast<float>();
  }
  int first_joint = 0;
  for (int j : joint_of_cluster)
    if (j >= 0) {
      first_joint = j;
      break;
    }
  m.skin_joints.resize(file_vertex.size());
  m.skin_weights.resize(file_vertex.size());
  std::vector<std::pair<float, int>> influences;
  for (size_t i = 0; i < file_vertex.size(); ++i) {
    influences.clear();
    if (file_vertex[i] < deformer.vertices.count) {
      const ufbx_skin_vertex& sv = deformer.vertices.data[file_vertex[i]];
      for (uint32_t k = 0; k < sv.num_weights; ++k) {
        const ufbx_skin_weight& w = deformer.weights.data[sv.weight_begin + k];
        const int j = joint_of_cluster[w.cluster_index];
        if (j < 0 || !(w.weight > 0)) continue;
        auto it = std::find_if(influences.begin(), influences.end(), [&](auto& e) { return e.second == j; });
        if (it != influences.end()) it->first += float(w.weight);
        else influences.push_back({float(w.weight), j});
      }
    }
    bool more = false;
    if (!strongest_four(influences, m.skin_joints[i], m.skin_weights[i], more)) {
      m.skin_joints[i] = {static_cast<uint16_t>(first_joint), 0, 0, 0};  // unweighted: follow the first bone
      m.skin_weights[i] = {1, 0, 0, 0};
      ++notes.zero_weights;
    }
    notes.extra_influences += more;
  }
}

// Unskinned node: rigidly bound to the nearest joint at or above it, with that joint's rest.
void bind_to_joint_above(const ufbx_node& node, const FbxJoints& joints, int joint_count, Mesh& m, Notes& notes) {
  int joint = -1;
  for (const ufbx_node* n = &node; n && joint < 0; n = n->parent) joint = joints.joint_of_node[n->typed_id];
  const Mat4 rest = joint < 0 ? Mat4::Identity() : fbx_matrix(joints.nodes[joint]->node_to_world);
  bind_rigidly(joint, rest, joint_count, m, notes);
}

// Each blend channel's full-weight shape as a morph target of the mesh's vertices.
void blend_shapes(const ufbx_mesh& mesh, const Eigen::Matrix3f& linear, const std::vector<uint32_t>& file_vertex,
                  Mesh& m, std::vector<const ufbx_blend_channel*>& channels, Notes& notes) {
  for (size_t d = 0; d < mesh.blend_deformers.count; ++d) {
    const ufbx_blend_deformer* deformer = mesh.blend_deformers.data[d];
    for (size_t c = 0; c < deformer->channels.count; ++c) {
      const ufbx_blend_channel* channel = deformer->channels.data[c];
      if (!channel->target_shape) continue;
      notes.in_between += channel->keyframes.count > 1;
      MorphTarget t;
      t.name = std::string(channel->name.data, channel->name.length);
      if (t.name.empty()) t.name = "target_" + std::to_string(m.morph_targets.size());
      t.position_deltas.resize(file_vertex.size());
      for (size_t i = 0; i < file_vertex.size(); ++i)
        t.position_deltas[i] = linear * vec3(ufbx_get_blend_shape_vertex_offset(channel->target_shape, file_vertex[i]));
      m.morph_targets.push_back(std::move(t));
      channels.push_back(channel);
    }
  }
}

Status import_mesh(const ufbx_node& node, const FbxJoints& joints, int joint_count, Mesh& m,
                   std::vector<const ufbx_blend_channel*>& channels, Notes& notes) {
  const ufbx_mesh& mesh = *node.mesh;
  Status s = limits::check("vertices", mesh.num_indices, limits::kVertices);
  if (s) s = limits::check("triangles", mesh.num_triangles, limits::kTriangles);
  if (!s) return s;
  const Eigen::Matrix4d geometry_to_model = fbx_matrix(node.geometry_to_world).cast<double>();
  const Eigen::Matrix3f linear = geometry_to_model.block<3, 3>(0, 0).cast<float>();
  const Eigen::Matrix3f normal_matrix = linear.inverse().transpose();
  const bool mirrored = linear.determinant() < 0;
  notes.mirrored += mirrored;
  // A corner without its vertex would move geometry: refused. One without its normal or UV loses
  // no geometry: that attribute is dropped from the mesh, with a note.
  for (size_t c = 0; c < mesh.vertex_indices.count; ++c)
    if (mesh.vertex_indices.data[c] == UFBX_NO_INDEX)
      return Status::error("face corner " + std::to_string(c) + " refers to a vertex the file does not have (" +
                           std::to_string(mesh.num_vertices) + " vertices)");
  const bool normals = mesh.vertex_normal.exists && every_corner_indexed(mesh.vertex_normal.indices);
  const bool uvs = mesh.vertex_uv.exists && every_corner_indexed(mesh.vertex_uv.indices);
  notes.dangling_attributes += (mesh.vertex_normal.exists && !normals) + (mesh.vertex_uv.exists && !uvs);

  std::map<CornerKey, uint32_t> vertex_of_corner;
  std::vector<uint32_t> file_vertex, tri(mesh.max_face_triangles * 3);
  for (size_t f = 0; f < mesh.faces.count; ++f) {
    const uint32_t n = ufbx_triangulate_face(tri.data(), tri.size(), &mesh, mesh.faces.data[f]);
    if (n == 0) ++notes.skipped_primitives;
    for (uint32_t t = 0; t < n; ++t) {
      std::array<uint32_t, 3> v;
      for (int k = 0; k < 3; ++k) {
        const uint32_t corner = tri[3 * t + k];
        const CornerKey key{mesh.vertex_indices.data[corner],
                            attribute_index(normals, mesh.vertex_normal.indices, corner),
                            attribute_index(uvs, mesh.vertex_uv.indices, corner)};
        auto [it, fresh] = vertex_of_corner.emplace(key, static_cast<uint32_t>(file_vertex.size()));
        if (fresh) {
          file_vertex.push_back(mesh.vertex_indices.data[corner]);
          const ufbx_vec3 q = mesh.vertices.data[mesh.vertex_indices.data[corner]];
          const Eigen::Vector4d p(q.x, q.y, q.z, 1.0);
          m.positions.push_back((geometry_to_model * p).head<3>().cast<float>());
          if (normals) m.normals.push_back((normal_matrix * vec3(mesh.vertex_normal.values.data[key[1]])).normalized());
          if (uvs) {
            const ufbx_vec2 uv = mesh.vertex_uv.values.data[key[2]];
            m.uvs.emplace_back(float(uv.x), float(1.0 - uv.y));  // FBX's origin is bottom-left, glTF's top-left
          }
        }
        v[k] = it->second;
      }
      if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
      if (mirrored) std::swap(v[1], v[2]);
      m.triangles.push_back(v);
    }
  }
  for (Vec3& n : m.normals)
    if (!n.allFinite()) n = Vec3::UnitY();
  if (mesh.skin_deformers.count > 0) {
    notes.extra_skins += mesh.skin_deformers.count > 1;
    skin(*mesh.skin_deformers.data[0], joints, geometry_to_model, file_vertex, joint_count, m, notes);
  } else {
    bind_to_joint_above(node, joints, joint_count, m, notes);
  }
  blend_shapes(mesh, linear, file_vertex, m, channels, notes);
  return Status::success();
}

}  // namespace

Status import_fbx_meshes(const ufbx_scene& scene, const FbxJoints& joints, Asset& asset,
                         std::vector<std::vector<const ufbx_blend_channel*>>& blend_channels) {
  Notes notes;
  const int nj = asset.skeleton.joint_count();
  for (size_t i = 0; i < scene.nodes.count; ++i) {
    const ufbx_node& node = *scene.nodes.data[i];
    if (!node.mesh || node.mesh->num_faces == 0) continue;
    Mesh m;
    m.name = std::string(node.name.data, node.name.length);
    if (m.name.empty()) m.name = std::string(node.mesh->name.data, node.mesh->name.length);
    if (m.name.empty()) m.name = "mesh_" + std::to_string(asset.meshes.size());
    std::vector<const ufbx_blend_channel*> channels;
    Status s = import_mesh(node, joints, nj, m, channels, notes);
    if (!s) return Status::error("mesh '" + m.name + "': " + s.message);
    if (m.triangles.empty()) continue;
    asset.meshes.push_back(std::move(m));
    blend_channels.push_back(std::move(channels));
  }
  append_mesh_notes(notes, asset.notes);
  return Status::success();
}

}  // namespace rigless
