#include "ground.h"

#include <cmath>

namespace rigless {

Status make_ground(const std::vector<Mesh>& meshes, const std::string& what, Ground& out) {
  out = Ground{};
  for (const Mesh& m : meshes) {
    const uint32_t base = static_cast<uint32_t>(out.positions.size());
    for (size_t i = 0; i < m.positions.size(); ++i) {
      if (!m.positions[i].allFinite())
        return Status::error(what + ": mesh '" + m.name + "' vertex " + std::to_string(i) + " is not finite");
      out.positions.push_back(m.positions[i]);
    }
    for (const auto& f : m.triangles) {
      if (f[0] >= m.positions.size() || f[1] >= m.positions.size() || f[2] >= m.positions.size())
        return Status::error(what + ": mesh '" + m.name + "' has a triangle index out of range");
      out.triangles.push_back({f[0] + base, f[1] + base, f[2] + base});
    }
  }
  if (out.triangles.empty()) return Status::error(what + ": the ground has no triangles");
  build_aabb_tree(out.positions, out.triangles, out.tree);
  return Status::success();
}

Status make_height_field_ground(const std::vector<float>& heights, int nx, int nz, float x0, float z0, float dx,
                                float dz, Ground& out) {
  if (nx < 2 || nz < 2 || heights.size() != static_cast<size_t>(nx) * nz)
    return Status::error("height field: need at least 2x2 heights and #heights = nx * nz");
  if (!(dx > 0) || !(dz > 0)) return Status::error("height field: spacing must be positive");
  Mesh m;
  m.name = "height field";
  for (int iz = 0; iz < nz; ++iz)
    for (int ix = 0; ix < nx; ++ix) {
      const float h = heights[static_cast<size_t>(iz) * nx + ix];
      if (!std::isfinite(h))
        return Status::error("height field: height " + std::to_string(iz * nx + ix) + " is not finite");
      m.positions.emplace_back(x0 + ix * dx, h, z0 + iz * dz);
    }
  for (int iz = 0; iz + 1 < nz; ++iz)
    for (int ix = 0; ix + 1 < nx; ++ix) {
      const uint32_t a = iz * nx + ix, b = a + 1, c = a + nx, d = c + 1;
      m.triangles.push_back({a, c, b});  // counter-clockwise seen from +Y
      m.triangles.push_back({b, c, d});
    }
  return make_ground({m}, "height field", out);
}

GroundHit project_to_ground(const Ground& ground, const Vec3& point, const ProjectOptions& options) {
  GroundHit out;
  const float len = options.direction.norm();
  if (!(len > 0) || !point.allFinite()) return out;
  const Vec3 dir = options.direction / len;
  const Vec3 origin = point - dir * options.window_above;
  const RayHit h = ray_cast(ground.tree, ground.positions, ground.triangles, origin, dir,
                            options.window_above + options.window_below);
  out.nodes_visited = h.nodes_visited;
  if (!h.hit) return out;
  const auto& f = ground.triangles[h.triangle];
  const Vec3& a = ground.positions[f[0]];
  Vec3 n = (ground.positions[f[1]] - a).cross(ground.positions[f[2]] - a);
  if (n.dot(dir) > 0) n = -n;
  out.hit = true;
  out.point = origin + dir * h.t;
  out.normal = n.normalized();
  return out;
}

}  // namespace rigless
