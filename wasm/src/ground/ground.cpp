#include "ground.h"

#include <algorithm>
#include <cmath>

namespace rigless {

namespace {

// Fills g.lattice when g is one regular lattice (see GroundLattice): every vertex within a
// thousandth of a cell of its lattice place, every triangle in the layout.
void find_lattice(Ground& g) {
  g.lattice = GroundLattice{};
  const auto& F = g.triangles;
  const auto& V = g.positions;
  if (F.size() < 2) return;
  for (const bool hf : {false, true}) {
    const int nx = static_cast<int>(hf ? F[0][1] : F[0][2]);
    if (nx < 2 || V.size() % nx != 0) continue;
    const int nz = static_cast<int>(V.size() / nx);
    if (nz < 2 || F.size() != static_cast<size_t>(2) * (nx - 1) * (nz - 1)) continue;
    bool layout = true;
    for (int iz = 0; layout && iz + 1 < nz; ++iz)
      for (int ix = 0; layout && ix + 1 < nx; ++ix) {
        const uint32_t a = iz * nx + ix, b = a + 1, c = a + nx, d = c + 1;
        const size_t i = 2 * (static_cast<size_t>(iz) * (nx - 1) + ix);
        const std::array<uint32_t, 3> t0 = hf ? std::array<uint32_t, 3>{a, c, b} : std::array<uint32_t, 3>{a, b, c};
        const std::array<uint32_t, 3> t1 = hf ? std::array<uint32_t, 3>{b, c, d} : std::array<uint32_t, 3>{b, d, c};
        layout = F[i] == t0 && F[i + 1] == t1;
      }
    if (!layout) continue;
    // Lattice steps along ix and iz in (x, z) from the far corners (a step from neighbours
    // carries their rounding, hundreds of times over a large grid), and the inverse map.
    const Vec3 &first = V[0], &row_end = V[nx - 1], &col_end = V[static_cast<size_t>(nz - 1) * nx];
    const float ax = (row_end.x() - first.x()) / (nx - 1), az = (row_end.z() - first.z()) / (nx - 1);
    const float bx = (col_end.x() - first.x()) / (nz - 1), bz = (col_end.z() - first.z()) / (nz - 1);
    const float det = ax * bz - bx * az;
    if (!(std::fabs(det) > 1e-12f)) return;
    GroundLattice l;
    l.nx = nx, l.nz = nz, l.height_field = hf, l.x0 = V[0].x(), l.z0 = V[0].z();
    l.inv[0] = bz / det, l.inv[1] = -bx / det, l.inv[2] = -az / det, l.inv[3] = ax / det;
    for (int iz = 0; iz < nz; ++iz)
      for (int ix = 0; ix < nx; ++ix) {
        const Vec3& p = V[static_cast<size_t>(iz) * nx + ix];
        const float dx = p.x() - l.x0, dz = p.z() - l.z0;
        const float u = l.inv[0] * dx + l.inv[1] * dz, v = l.inv[2] * dx + l.inv[3] * dz;
        if (!(std::fabs(u - ix) < 1e-3f && std::fabs(v - iz) < 1e-3f)) return;
      }
    l.valid = true;
    g.lattice = l;
    return;
  }
}

// A vertical ray (direction (0, +-1, 0)) over a lattice ground: the nearest hit in [0, t_max]
// among the triangles of the cells within a hundredth of a cell of the ray (one cell but near
// its borders), tested as the tree tests them.
RayHit lattice_cast(const Ground& g, const Vec3& origin, const Vec3& dir, float t_max) {
  const GroundLattice& l = g.lattice;
  RayHit best;
  const float dx = origin.x() - l.x0, dz = origin.z() - l.z0;
  const float u = l.inv[0] * dx + l.inv[1] * dz, v = l.inv[2] * dx + l.inv[3] * dz;
  constexpr float kMargin = 0.01f;
  const int u0 = std::max(0, static_cast<int>(std::floor(u - kMargin)));
  const int u1 = std::min(l.nx - 2, static_cast<int>(std::floor(u + kMargin)));
  const int v0 = std::max(0, static_cast<int>(std::floor(v - kMargin)));
  const int v1 = std::min(l.nz - 2, static_cast<int>(std::floor(v + kMargin)));
  float best_t = t_max;
  for (int iz = v0; iz <= v1; ++iz)
    for (int ix = u0; ix <= u1; ++ix) {
      const size_t first = 2 * (static_cast<size_t>(iz) * (l.nx - 1) + ix);
      for (size_t i = first; i < first + 2; ++i) {
        const auto& f = g.triangles[i];
        float t;
        if (ray_triangle(origin, dir, g.positions[f[0]], g.positions[f[1]], g.positions[f[2]], t) && t >= 0.0f &&
            nearer_hit(t, static_cast<int>(i), best_t, best)) {
          best_t = t;
          best.hit = true;
          best.t = t;
          best.triangle = static_cast<int>(i);
        }
      }
    }
  return best;
}

GroundAreas measure_areas(const std::vector<Vec3>& p, const std::vector<std::array<uint32_t, 3>>& F) {
  constexpr float kFacing = 0.8660254f;  // cos 30°
  GroundAreas a;
  for (const Vec3& v : p) a.lo = a.lo.cwiseMin(v), a.hi = a.hi.cwiseMax(v);
  for (const auto& f : F) {
    const Vec3 n = (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]);
    const double area = 0.5 * n.norm();
    if (!(area > 0) || !std::isfinite(area)) continue;
    a.total += area;
    if (std::abs(n.y()) >= kFacing * n.norm()) a.facing_y += area;
    if (std::abs(n.z()) >= kFacing * n.norm()) a.facing_z += area;
  }
  return a;
}

}  // namespace

void index_ground(Ground& ground) {
  build_aabb_tree(ground.positions, ground.triangles, ground.tree);
  find_lattice(ground);
  ground.areas = measure_areas(ground.positions, ground.triangles);
}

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
  index_ground(out);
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
  const float t_max = options.window_above + options.window_below;
  const RayHit h = ground.lattice.valid && dir.x() == 0.0f && dir.z() == 0.0f
                       ? lattice_cast(ground, origin, dir, t_max)
                       : ray_cast(ground.tree, ground.positions, ground.triangles, origin, dir, t_max);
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
