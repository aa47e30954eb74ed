#include "marching_tetrahedra.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace rigless {

void marching_tetrahedra(const std::function<float(const Vec3&)>& field, const GridSpec& grid, std::vector<Vec3>& V,
                         std::vector<std::array<uint32_t, 3>>& F) {
  V.clear();
  F.clear();
  const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
  if (nx < 2 || ny < 2 || nz < 2) return;
  auto id = [&](int i, int j, int k) {
    return static_cast<int64_t>(i) + nx * (static_cast<int64_t>(j) + int64_t(ny) * k);
  };
  auto point = [&](int64_t g) {
    const int i = static_cast<int>(g % nx), j = static_cast<int>((g / nx) % ny),
              k = static_cast<int>(g / (int64_t(nx) * ny));
    return Eigen::Vector3i(i, j, k);
  };
  std::vector<float> value(static_cast<size_t>(nx) * ny * nz);
  auto at = [&](float i, float j, float k) -> Vec3 { return grid.origin + grid.cell * Vec3(i, j, k); };
  const int block = grid.lipschitz > 0.0f ? 4 : 1;  // points per block side
  const float reach = grid.lipschitz * grid.cell * 0.5f * (block - 1) * std::sqrt(3.0f);  // centre to corner
  for (int k0 = 0; k0 < nz; k0 += block)
    for (int j0 = 0; j0 < ny; j0 += block)
      for (int i0 = 0; i0 < nx; i0 += block) {
        const int i1 = std::min(i0 + block, nx), j1 = std::min(j0 + block, ny), k1 = std::min(k0 + block, nz);
        float far = 0.0f;  // the block's shared value when it lies wholly on one side
        if (block > 1) {
          const float c = field(at(0.5f * (i0 + i1 - 1), 0.5f * (j0 + j1 - 1), 0.5f * (k0 + k1 - 1)));
          if (std::abs(c) > reach) far = c;
        }
        for (int k = k0; k < k1; ++k)
          for (int j = j0; j < j1; ++j)
            for (int i = i0; i < i1; ++i)
              value[id(i, j, k)] = far != 0.0f ? far : field(at(float(i), float(j), float(k)));
      }

  // One vertex per crossed grid edge, shared by every tetrahedron that uses the edge.
  std::unordered_map<int64_t, uint32_t> edge_vertex;
  const int64_t n = int64_t(nx) * ny * nz;
  auto vertex = [&](int64_t in, int64_t out) {
    const int64_t key = std::min(in, out) * n + std::max(in, out);
    auto found = edge_vertex.find(key);
    if (found != edge_vertex.end()) return found->second;
    const float t = std::clamp(value[in] / (value[in] - value[out]), 1e-3f, 1.0f - 1e-3f);
    const Vec3 a = point(in).cast<float>(), b = point(out).cast<float>();
    V.push_back(grid.origin + grid.cell * (a + t * (b - a)));
    return edge_vertex[key] = static_cast<uint32_t>(V.size() - 1);
  };
  // Orients a triangle by the edge midpoints (exact in grid units): its normal must point from
  // the inside corners of the tetrahedron to the outside ones.
  auto emit = [&](const std::array<std::pair<int64_t, int64_t>, 3>& edges, const Vec3& inward_to_outward) {
    Vec3 m[3];
    std::array<uint32_t, 3> tri;
    for (int e = 0; e < 3; ++e) {
      m[e] = 0.5f * (point(edges[e].first) + point(edges[e].second)).cast<float>();
      tri[e] = vertex(edges[e].first, edges[e].second);
    }
    if ((m[1] - m[0]).cross(m[2] - m[0]).dot(inward_to_outward) < 0.0f) std::swap(tri[1], tri[2]);
    F.push_back(tri);
  };

  static const int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        int64_t corner[8];
        bool any_in = false, any_out = false;
        for (int c = 0; c < 8; ++c) {
          corner[c] = id(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          (value[corner[c]] < 0.0f ? any_in : any_out) = true;
        }
        if (!any_in || !any_out) continue;
        for (const auto& p : kPerm) {
          const int64_t tet[4] = {corner[0], corner[1 << p[0]], corner[(1 << p[0]) | (1 << p[1])], corner[7]};
          int64_t in[4], out[4];
          int n_in = 0, n_out = 0;
          for (int64_t g : tet) {
            if (value[g] < 0.0f) in[n_in++] = g;
            else out[n_out++] = g;
          }
          if (n_in == 0 || n_out == 0) continue;
          Vec3 c_in = Vec3::Zero(), c_out = Vec3::Zero();
          for (int e = 0; e < n_in; ++e) c_in += point(in[e]).cast<float>() / float(n_in);
          for (int e = 0; e < n_out; ++e) c_out += point(out[e]).cast<float>() / float(n_out);
          const Vec3 dir = c_out - c_in;
          if (n_in == 1) {
            emit({{{in[0], out[0]}, {in[0], out[1]}, {in[0], out[2]}}}, dir);
          } else if (n_out == 1) {
            emit({{{in[0], out[0]}, {in[1], out[0]}, {in[2], out[0]}}}, dir);
          } else {  // two in, two out: the cut is a quad, split along one diagonal
            emit({{{in[0], out[0]}, {in[0], out[1]}, {in[1], out[1]}}}, dir);
            emit({{{in[0], out[0]}, {in[1], out[1]}, {in[1], out[0]}}}, dir);
          }
        }
      }
}

}  // namespace rigless
