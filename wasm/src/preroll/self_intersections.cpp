#include "self_intersections.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <tuple>

namespace rigless::preroll {

namespace {

// Segment p..q against triangle a, b, c (Moller-Trumbore); a segment in the triangle's plane
// does not count (coplanar contact is left out).
bool segment_hits_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d d = q - p, e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) <= 1e-14 * e1.norm() * e2.norm() * d.norm()) return false;
  const Eigen::Vector3d s = p - a;
  const double u = s.dot(h) / det;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d k = s.cross(e1);
  const double v = d.dot(k) / det;
  if (v < 0.0 || u + v > 1.0) return false;
  const double t = e2.dot(k) / det;
  return t >= 0.0 && t <= 1.0;
}

bool triangles_cross(const Eigen::Vector3d (&x)[3], const Eigen::Vector3d (&y)[3]) {
  for (int k = 0; k < 3; ++k) {
    if (segment_hits_triangle(x[k], x[(k + 1) % 3], y[0], y[1], y[2])) return true;
    if (segment_hits_triangle(y[k], y[(k + 1) % 3], x[0], x[1], x[2])) return true;
  }
  return false;
}

}  // namespace

std::vector<int> weld_ids(const Vertices& V, double tolerance) {
  const Eigen::Index n = V.rows();
  std::vector<int> weld(static_cast<size_t>(n));
  std::iota(weld.begin(), weld.end(), 0);
  if (n == 0 || !(tolerance > 0)) return weld;
  using Key = std::tuple<int64_t, int64_t, int64_t, int>;
  std::vector<Key> keys(static_cast<size_t>(n));
  for (Eigen::Index v = 0; v < n; ++v)
    keys[v] = {std::llround(V(v, 0) / tolerance), std::llround(V(v, 1) / tolerance), std::llround(V(v, 2) / tolerance),
               static_cast<int>(v)};
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i)
    if (std::get<0>(keys[i]) == std::get<0>(keys[i - 1]) && std::get<1>(keys[i]) == std::get<1>(keys[i - 1]) &&
        std::get<2>(keys[i]) == std::get<2>(keys[i - 1]))
      weld[std::get<3>(keys[i])] = weld[std::get<3>(keys[i - 1])];  // sorted by index last: the smallest leads
  return weld;
}

void intersecting_pairs(const Vertices& V, const Faces& F, const std::vector<int>& weld, std::vector<uint64_t>& pairs) {
  pairs.clear();
  const Eigen::Index nf = F.rows();
  if (nf < 2) return;
  double edge_sum = 0.0;
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) edge_sum += (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm();
  const Eigen::RowVector3d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
  const double extent = (hi - lo).maxCoeff();
  if (!(extent > 0)) return;
  // Cells of about two mean edges, at most 256 along an axis.
  const double cell = std::max(2.0 * edge_sum / (3.0 * nf), extent / 256.0);
  const Eigen::Array3i dims = (((hi - lo) / cell).array().floor().cast<int>() + 1).transpose();

  std::vector<Eigen::AlignedBox3d> box(static_cast<size_t>(nf));
  std::vector<std::pair<int64_t, int>> cells;  // (cell index, face)
  cells.reserve(static_cast<size_t>(nf) * 4);
  auto cell_of = [&](const Eigen::Vector3d& p) {
    return (((p - lo.transpose()) / cell).array().floor().cast<int>().min(dims - 1).max(0)).eval();
  };
  for (Eigen::Index f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) box[f].extend(Eigen::Vector3d(V.row(F(f, k))));
    const Eigen::Array3i a = cell_of(box[f].min()), b = cell_of(box[f].max());
    for (int i = a.x(); i <= b.x(); ++i)
      for (int j = a.y(); j <= b.y(); ++j)
        for (int k = a.z(); k <= b.z(); ++k)
          cells.emplace_back((static_cast<int64_t>(i) * dims.y() + j) * dims.z() + k, static_cast<int>(f));
  }
  std::sort(cells.begin(), cells.end());
  auto shares_vertex = [&](int f, int g) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (weld[F(f, a)] == weld[F(g, b)]) return true;
    return false;
  };
  for (size_t s = 0; s < cells.size();) {
    size_t e = s;
    while (e < cells.size() && cells[e].first == cells[s].first) ++e;
    for (size_t i = s; i < e; ++i)
      for (size_t j = i + 1; j < e; ++j) {
        const int f = cells[i].second, g = cells[j].second;
        if (!box[f].intersects(box[g]) || shares_vertex(f, g)) continue;
        // Test each pair once: in the cell holding the low corner of the boxes' overlap.
        const Eigen::Array3i c = cell_of(box[f].intersection(box[g]).min());
        if ((static_cast<int64_t>(c.x()) * dims.y() + c.y()) * dims.z() + c.z() != cells[s].first) continue;
        const Eigen::Vector3d x[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
        const Eigen::Vector3d y[3] = {V.row(F(g, 0)), V.row(F(g, 1)), V.row(F(g, 2))};
        if (triangles_cross(x, y))
          pairs.push_back(static_cast<uint64_t>(std::min(f, g)) << 32 | static_cast<uint64_t>(std::max(f, g)));
      }
    s = e;
  }
  std::sort(pairs.begin(), pairs.end());
}

}  // namespace rigless::preroll
