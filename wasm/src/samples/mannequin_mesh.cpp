#include "mannequin_mesh.h"

#include <algorithm>
#include <cmath>

#include "../core/fk.h"
#include "body_parts.h"
#include "collapse_edges.h"
#include "marching_tetrahedra.h"

namespace rigless {

namespace {

const float kBlend = 0.03f;       // smooth-union radius between parts, metres
const float kSkinFalloff = 0.012f;  // how fast a part's influence fades with its distance, metres

// Skin weights from the parts' distances: a part at distance d beyond the nearest one weighs
// exp(-d / falloff), so weights blend smoothly where the parts of two bones meet (knees, elbows).
void skin_vertex(const std::vector<BodyPart>& parts, int joint_count, const Vec3& p, std::array<uint16_t, 4>& joints,
                 std::array<float, 4>& weights) {
  std::vector<float> distance(parts.size());
  float nearest = 1e9f;
  for (size_t i = 0; i < parts.size(); ++i) nearest = std::min(nearest, distance[i] = parts[i].distance(p));
  std::vector<float> per_joint(joint_count, 0.0f);
  for (size_t i = 0; i < parts.size(); ++i)
    per_joint[parts[i].joint] += std::exp(-(distance[i] - nearest) / kSkinFalloff);
  std::vector<int> order(joint_count);
  for (int j = 0; j < joint_count; ++j) order[j] = j;
  std::partial_sort(order.begin(), order.begin() + 4, order.end(),
                    [&](int a, int b) { return per_joint[a] > per_joint[b]; });
  float sum = 0.0f;
  for (int k = 0; k < 4; ++k) {
    const float w = per_joint[order[k]];
    weights[k] = w > 1e-3f * per_joint[order[0]] ? w : 0.0f;
    joints[k] = static_cast<uint16_t>(weights[k] > 0.0f ? order[k] : 0);
    sum += weights[k];
  }
  for (float& w : weights) w /= sum;
}

}  // namespace

Mesh mannequin_mesh(const Skeleton& skeleton, float cell, int target_triangles) {
  const std::vector<BodyPart> parts = mannequin_body(skeleton);
  auto field = [&](const Vec3& p) { return body_field(parts, p, kBlend); };

  // Grid over all parts with one empty cell of margin, so the surface closes inside it.
  Vec3 lo = Vec3::Constant(1e9f), hi = Vec3::Constant(-1e9f);
  for (const BodyPart& part : parts) {
    Vec3 a, b;
    part.bounds(a, b);
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
  }
  GridSpec grid;
  grid.cell = cell;
  grid.lipschitz = 1.5f;  // the parts are distance fields, ellipsoids only approximately
  grid.origin = lo - Vec3::Constant(2.0f * cell);
  const Vec3 size = (hi - lo) / cell;
  grid.nx = static_cast<int>(std::ceil(size.x())) + 5;
  grid.ny = static_cast<int>(std::ceil(size.y())) + 5;
  grid.nz = static_cast<int>(std::ceil(size.z())) + 5;

  Mesh mesh;
  mesh.name = "mannequin";
  marching_tetrahedra(field, grid, mesh.positions, mesh.triangles);

  // The field's gradient (central differences) gives normals and projects points onto the surface.
  const float h = 0.25f * cell;
  auto gradient = [&](const Vec3& p) {
    Vec3 g;
    for (int axis = 0; axis < 3; ++axis) {
      const Vec3 e = h * Vec3::Unit(axis);
      g[axis] = (field(p + e) - field(p - e)) / (2.0f * h);
    }
    return g;
  };
  auto onto_surface = [&](const Vec3& start) {
    Vec3 p = start;
    for (int step = 0; step < 2; ++step) {
      const Vec3 g = gradient(p);
      if (g.squaredNorm() < 1e-6f) break;
      p -= field(p) * g / g.squaredNorm();
    }
    return (p - start).norm() < cell ? p : start;
  };
  // Marching tetrahedra makes many thin triangles; collapsing the shortest edges evens them out.
  // Merged vertices go to edge midpoints, and every vertex is put back on the surface after.
  collapse_edges(mesh.positions, mesh.triangles, target_triangles, [](const Vec3& midpoint) { return midpoint; });
  for (Vec3& p : mesh.positions) p = onto_surface(p);

  mesh.normals.resize(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3 g = gradient(mesh.positions[v]);
    mesh.normals[v] = g.norm() > 0.0f ? Vec3(g.normalized()) : Vec3::UnitY();
  }

  const int joint_count = skeleton.joint_count();
  mesh.skin_joints.resize(mesh.positions.size());
  mesh.skin_weights.resize(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v)
    skin_vertex(parts, joint_count, mesh.positions[v], mesh.skin_joints[v], mesh.skin_weights[v]);

  std::vector<Mat4> rest_model;
  local_to_model(skeleton, skeleton.rest_local, rest_model);
  mesh.inverse_bind.resize(rest_model.size());
  for (size_t j = 0; j < rest_model.size(); ++j) mesh.inverse_bind[j] = rest_model[j].inverse();
  return mesh;
}

}  // namespace rigless
