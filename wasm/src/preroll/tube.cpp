#include "tube.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace rigless::preroll {

void make_tube(double radius, double length, int segments, int rings, Vertices& V, Faces& F) {
  segments = std::max(segments, 3);
  rings = std::max(rings, 2);
  const int side = segments * rings;
  V.resize(side + 2, 3);
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * M_PI * s / segments;
      V.row(r * segments + s) << radius * std::cos(a), length * r / (rings - 1), -radius * std::sin(a);
    }
  V.row(side) << 0, 0, 0;       // bottom cap centre
  V.row(side + 1) << 0, length, 0;  // top cap centre
  F.resize(2 * segments * (rings - 1) + 2 * segments, 3);
  int f = 0;
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const int a = r * segments + s, b = r * segments + (s + 1) % segments;
      const int c = a + segments, d = b + segments;
      F.row(f++) << a, b, d;
      F.row(f++) << a, d, c;
    }
  for (int s = 0; s < segments; ++s) {
    const int n = (s + 1) % segments, top = (rings - 1) * segments;
    F.row(f++) << side, n, s;
    F.row(f++) << side + 1, top + s, top + n;
  }
}

void bend_twist_tube(const Vertices& V, double length, double bend_degrees, double twist_degrees, Vertices& out) {
  const double to_rad = M_PI / 180.0;
  const Eigen::Vector3d pivot(0, 0.3 * length, 0);
  out.resize(V.rows(), 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v);
    const double x = std::clamp((p.y() / length - 0.3) / 0.4, 0.0, 1.0);
    const double w = x * x * (3.0 - 2.0 * x);
    const Eigen::Vector3d twisted = Eigen::AngleAxisd(w * twist_degrees * to_rad, Eigen::Vector3d::UnitY()) * p;
    out.row(v) = pivot + Eigen::AngleAxisd(w * bend_degrees * to_rad, Eigen::Vector3d::UnitZ()) * (twisted - pivot);
  }
}

}  // namespace rigless::preroll
