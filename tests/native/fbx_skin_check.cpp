// FBX skinning against ufbx's own evaluation (tests/unit/fbx_skinning.test.mjs):
//   fbx_skin_check FILE.fbx ...
// For every skinned mesh of each file and four frames of every clip, the vertices Rigless skins
// (import_fbx's skeleton, sampled clip, inverse bind matrices, weights; the core's FK) are compared
// with the vertices ufbx skins itself (ufbx_evaluate_scene with evaluate_skinning) at the same time.
// Meshes with blend shapes are left out (ufbx's evaluated positions of an unskinned mesh do not
// include them). Vertices are paired by their rest position. One line per file:
//   "<file>: worst <m> m (<m> m where ufbx has at most 4 influences) over <V> vertices x <F> frames"
// (Rigless keeps a vertex's 4 strongest influences, ufbx all of them.)
// Exit 1 when a file fails to load or a mesh cannot be paired.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "core/fk.h"
#include "io/fbx.h"
#include "io/fbx_import_parts.h"

using namespace rigless;

namespace {

Vec3 vec3(const ufbx_vec3& v) { return Vec3(float(v.x), float(v.y), float(v.z)); }

// Rest positions on a 1e-4 m grid: the cells that pair our vertices with ufbx's corners.
using Cell = std::array<long long, 3>;
Cell cell(const Vec3& p) { return {std::llround(p.x() * 1e4), std::llround(p.y() * 1e4), std::llround(p.z() * 1e4)}; }

struct Skinned {
  Vec3 rest, posed;
  bool at_most_four;  // ufbx's vertex has at most 4 influences
};

// Vertex v skinned by the core's model matrices of one frame.
Vec3 skin(const Mesh& m, const std::vector<Mat4>& model, int v) {
  Vec3 out = Vec3::Zero();
  const Eigen::Vector4f p(m.positions[v].x(), m.positions[v].y(), m.positions[v].z(), 1.0f);
  for (int k = 0; k < 4; ++k) {
    const float w = m.skin_weights[v][k];
    if (w > 0) out += w * (model[m.skin_joints[v][k]] * m.inverse_bind[m.skin_joints[v][k]] * p).head<3>();
  }
  return out;
}

bool check(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Asset asset;
  if (Status s = import_fbx(bytes, {}, asset); !s)
    return std::fprintf(stderr, "%s: %s\n", path.c_str(), s.message.c_str()), false;
  ufbx_load_opts opts = fbx_load_options();
  ufbx_error error;
  ufbx_scene* scene = ufbx_load_memory(bytes.data(), bytes.size(), &opts, &error);
  if (!scene) return std::fprintf(stderr, "%s: ufbx: %s\n", path.c_str(), error.description.data), false;

  // The mesh nodes in the importer's order (scene order, with faces), paired with asset.meshes.
  std::vector<const ufbx_node*> mesh_nodes;
  for (size_t i = 0; i < scene->nodes.count; ++i)
    if (scene->nodes.data[i]->mesh && scene->nodes.data[i]->mesh->num_faces > 0)
      mesh_nodes.push_back(scene->nodes.data[i]);
  bool ok = mesh_nodes.size() == asset.meshes.size();
  double worst = 0, worst_four = 0;
  size_t vertices = 0, frames = 0;
  for (size_t c = 0; ok && c < asset.clips.size(); ++c) {
    const Clip& clip = asset.clips[c];
    const ufbx_anim_stack* stack = scene->anim_stacks.data[c];
    for (int f : {0, clip.frame_count / 3, 2 * clip.frame_count / 3, clip.frame_count - 1}) {
      std::vector<Transform> local(clip.local.begin() + size_t(f) * clip.joint_count,
                                   clip.local.begin() + size_t(f + 1) * clip.joint_count);
      std::vector<Mat4> model;
      local_to_model(asset.skeleton, local, model);
      ufbx_evaluate_opts eval = {};
      eval.evaluate_skinning = true;
      ufbx_scene* posed =
          ufbx_evaluate_scene(scene, stack->anim, stack->time_begin + f / double(clip.fps), &eval, &error);
      if (!posed) return std::fprintf(stderr, "%s: ufbx evaluate: %s\n", path.c_str(), error.description.data), false;
      ++frames;
      for (size_t mi = 0; mi < asset.meshes.size(); ++mi) {
        const Mesh& m = asset.meshes[mi];
        if (!m.skinned() || !m.morph_targets.empty()) continue;
        const ufbx_node* rest_node = mesh_nodes[mi];
        const ufbx_node* node = posed->nodes.data[rest_node->typed_id];
        const ufbx_mesh& mesh = *node->mesh;
        const ufbx_skin_deformer* deformer =
            rest_node->mesh->skin_deformers.count ? rest_node->mesh->skin_deformers.data[0] : nullptr;
        std::map<Cell, std::vector<Skinned>> ufbx_skinned;
        for (size_t corner = 0; corner < mesh.num_indices; ++corner) {
          const uint32_t fv = rest_node->mesh->vertex_indices.data[corner];
          const Vec3 rest = fbx_matrix(rest_node->geometry_to_world).block<3, 4>(0, 0) *
                            vec3(rest_node->mesh->vertices.data[fv]).homogeneous();
          ufbx_vec3 p = ufbx_get_vertex_vec3(&mesh.skinned_position, corner);
          if (mesh.skinned_is_local) p = ufbx_transform_position(&node->geometry_to_world, p);
          ufbx_skinned[cell(rest)].push_back(
              {rest, vec3(p), !deformer || deformer->vertices.data[fv].num_weights <= 4});
        }
        for (int v = 0; v < m.vertex_count(); ++v) {
          const Vec3 ours = skin(m, model, v);
          const Skinned* best = nullptr;
          const Cell at = cell(m.positions[v]);
          for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy)
              for (long long dz = -1; dz <= 1; ++dz) {
                auto it = ufbx_skinned.find({at[0] + dx, at[1] + dy, at[2] + dz});
                if (it == ufbx_skinned.end()) continue;
                for (const Skinned& u : it->second)
                  if ((u.rest - m.positions[v]).norm() < 1e-5f &&
                      (!best || (ours - u.posed).norm() < (ours - best->posed).norm()))
                    best = &u;
              }
          if (!best) {
            std::fprintf(stderr, "%s: mesh %s vertex %d has no ufbx vertex at its rest position\n", path.c_str(),
                         m.name.c_str(), v);
            ok = false;
            break;
          }
          const double d = (ours - best->posed).norm();
          worst = std::max(worst, d);
          if (best->at_most_four) worst_four = std::max(worst_four, d);
          vertices += f == 0 && c == 0;
        }
      }
      ufbx_free_scene(posed);
    }
  }
  ufbx_free_scene(scene);
  std::printf("%s: worst %.3g m (%.3g m where ufbx has at most 4 influences) over %zu vertices x %zu frames\n",
              path.c_str(), worst, worst_four, vertices, frames);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  bool ok = argc > 1;
  for (int i = 1; i < argc; ++i) ok = check(argv[i]) && ok;
  return ok ? 0 : 1;
}
