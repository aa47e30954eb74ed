#include "enclosed_volume.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <vector>

namespace rigless::preroll {

double enclosed_volume(const Vertices& V, const Faces& F) {
  if (V.rows() == 0) return 0.0;
  const Eigen::RowVector3d o = V.colwise().mean();  // relative to the centroid: less cancellation
  double six_v = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)) - o, b = V.row(F(f, 1)) - o, c = V.row(F(f, 2)) - o;
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

bool is_closed(const Faces& F) {
  std::vector<uint64_t> edges;
  edges.reserve(static_cast<size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = static_cast<uint32_t>(F(f, k)), b = static_cast<uint32_t>(F(f, (k + 1) % 3));
      edges.push_back(std::min(a, b) << 32 | std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i != 2) return false;
    i = j;
  }
  return !edges.empty();
}

}  // namespace rigless::preroll
