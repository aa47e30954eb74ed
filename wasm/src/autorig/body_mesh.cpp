#include "body_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <utility>

namespace rigless::autorig {

namespace {

struct CellHash {
  size_t operator()(const std::array<int64_t, 3>& c) const {
    return static_cast<size_t>(c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL);
  }
};

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

Status weld_mesh(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles, BodyMesh& out) {
  out = BodyMesh{};
  const size_t nv = positions.size();
  if (nv == 0 || triangles.empty()) return Status::error("the mesh is empty");
  std::vector<char> referenced(nv, 0);
  for (size_t f = 0; f < triangles.size(); ++f)
    for (uint32_t v : triangles[f]) {
      if (v >= nv) return Status::error("triangle " + std::to_string(f) + " uses missing vertex " + std::to_string(v));
      referenced[v] = 1;
    }
  Vec3 lo = Vec3::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (size_t i = 0; i < nv; ++i) {
    if (!referenced[i]) continue;
    if (!positions[i].allFinite()) return Status::error("vertex " + std::to_string(i) + " is not finite");
    lo = lo.cwiseMin(positions[i]);
    hi = hi.cwiseMax(positions[i]);
  }
  const float cell = std::max(1e-6f * (hi - lo).norm(), 1e-12f);
  // Hash on a grid of `cell`; a vertex merges with the first earlier vertex within `cell` in
  // its own or a neighbouring grid cell.
  std::unordered_map<std::array<int64_t, 3>, std::vector<uint32_t>, CellHash> grid;
  out.weld.resize(nv);
  out.input_vertex_count = static_cast<int>(nv);
  for (size_t i = 0; i < nv; ++i) {
    out.weld[i] = kUnused;
    if (!referenced[i]) continue;
    const Vec3& p = positions[i];
    const std::array<int64_t, 3> c = {static_cast<int64_t>(std::floor((p.x() - lo.x()) / cell)),
                                      static_cast<int64_t>(std::floor((p.y() - lo.y()) / cell)),
                                      static_cast<int64_t>(std::floor((p.z() - lo.z()) / cell))};
    int64_t found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (uint32_t w : it->second)
            if ((out.positions[w] - p).norm() <= cell) {
              found = w;
              break;
            }
        }
    if (found < 0) {
      found = static_cast<int64_t>(out.positions.size());
      out.positions.push_back(p);
      grid[c].push_back(static_cast<uint32_t>(found));
    }
    out.weld[i] = static_cast<uint32_t>(found);
  }
  std::unordered_map<uint64_t, int> edge_use;
  for (const Triangle& t : triangles) {
    const Triangle w = {out.weld[t[0]], out.weld[t[1]], out.weld[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
    out.triangles.push_back(w);
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = std::min(w[k], w[(k + 1) % 3]), b = std::max(w[k], w[(k + 1) % 3]);
      ++edge_use[a << 32 | b];
    }
  }
  if (out.triangles.empty()) return Status::error("every triangle of the mesh is degenerate");
  for (const auto& e : edge_use) out.boundary_edges += e.second == 1;
  std::vector<int> parent(out.positions.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(out.positions.size(), 0);
  for (const Triangle& t : out.triangles) {
    for (uint32_t v : t) used[v] = 1;
    parent[find_root(parent, t[1])] = find_root(parent, t[0]);
    parent[find_root(parent, t[2])] = find_root(parent, t[0]);
  }
  for (size_t v = 0; v < parent.size(); ++v)
    out.shell_count += used[v] && find_root(parent, static_cast<int>(v)) == static_cast<int>(v);
  return Status::success();
}

float keep_largest_shell(const BodyMesh& all, BodyMesh& main, std::vector<uint32_t>& nearest) {
  nearest.assign(all.weld.size(), kUnused);
  main = all;
  if (all.shell_count <= 1) return 1.0f;
  // Shells by union-find over the triangles, areas per shell root.
  const size_t nw = all.positions.size();
  std::vector<int> parent(nw);
  std::iota(parent.begin(), parent.end(), 0);
  for (const Triangle& t : all.triangles) {
    parent[find_root(parent, t[1])] = find_root(parent, t[0]);
    parent[find_root(parent, t[2])] = find_root(parent, t[0]);
  }
  std::vector<double> area(nw, 0.0);
  double total = 0.0;
  for (const Triangle& t : all.triangles) {
    const Vec3& a = all.positions[t[0]];
    const double A = 0.5 * (all.positions[t[1]] - a).cross(all.positions[t[2]] - a).norm();
    area[find_root(parent, t[0])] += A;
    total += A;
  }
  const int root = static_cast<int>(std::max_element(area.begin(), area.end()) - area.begin());

  // The main shell, renumbered.
  std::vector<uint32_t> remap(nw, kUnused);
  main.positions.clear();
  main.triangles.clear();
  for (const Triangle& t : all.triangles) {
    if (find_root(parent, t[0]) != root) continue;
    Triangle m;
    for (int k = 0; k < 3; ++k) {
      if (remap[t[k]] == kUnused) {
        remap[t[k]] = static_cast<uint32_t>(main.positions.size());
        main.positions.push_back(all.positions[t[k]]);
      }
      m[k] = remap[t[k]];
    }
    main.triangles.push_back(m);
  }
  main.shell_count = 1;
  std::unordered_map<uint64_t, int> edge_use;
  for (const Triangle& t : main.triangles)
    for (int k = 0; k < 3; ++k)
      ++edge_use[uint64_t(std::min(t[k], t[(k + 1) % 3])) << 32 | std::max(t[k], t[(k + 1) % 3])];
  main.boundary_edges = 0;
  for (const auto& e : edge_use) main.boundary_edges += e.second == 1;

  // Nearest main vertex of every other shell's vertex: main vertices sorted along x, each query
  // scans outwards in x while the x gap alone is below the best distance found.
  std::vector<uint32_t> order(main.positions.size());
  std::iota(order.begin(), order.end(), 0u);
  const std::vector<Vec3>& M = main.positions;
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return M[a].x() < M[b].x(); });
  std::vector<uint32_t> closest(nw, kUnused);
  for (size_t i = 0; i < all.weld.size(); ++i) {
    const uint32_t w = all.weld[i];
    main.weld[i] = w == kUnused ? kUnused : remap[w];
    if (w == kUnused || remap[w] != kUnused) continue;
    if (closest[w] == kUnused) {
      const Vec3& p = all.positions[w];
      const ptrdiff_t start =
          std::lower_bound(order.begin(), order.end(), p.x(), [&](uint32_t b, float x) { return M[b].x() < x; }) -
          order.begin();
      float best = std::numeric_limits<float>::max();
      for (ptrdiff_t k = start; k < static_cast<ptrdiff_t>(order.size()) && M[order[k]].x() - p.x() < best; ++k)
        if (const float d = (M[order[k]] - p).norm(); d < best) best = d, closest[w] = order[k];
      for (ptrdiff_t k = start - 1; k >= 0 && p.x() - M[order[k]].x() < best; --k)
        if (const float d = (M[order[k]] - p).norm(); d < best) best = d, closest[w] = order[k];
    }
    nearest[i] = closest[w];
  }
  return total > 0 ? static_cast<float>(area[root] / total) : 1.0f;
}

void welded_positions(const BodyMesh& body, const std::vector<Vec3>& input, std::vector<Vec3>& out) {
  out.assign(body.positions.size(), Vec3::Zero());
  std::vector<int> count(body.positions.size(), 0);
  for (size_t i = 0; i < input.size() && i < body.weld.size(); ++i) {
    if (body.weld[i] == kUnused) continue;
    out[body.weld[i]] += input[i];
    ++count[body.weld[i]];
  }
  for (size_t w = 0; w < out.size(); ++w)
    if (count[w]) out[w] /= static_cast<float>(count[w]);
}

}  // namespace rigless::autorig
