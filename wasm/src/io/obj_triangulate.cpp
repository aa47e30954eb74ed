#include "obj_triangulate.h"

#include <cmath>

namespace rigless {
namespace {

using Vec2d = Eigen::Vector2d;
using Vec3d = Eigen::Vector3d;

double cross(const Vec2d& a, const Vec2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Turn at b of a -> b -> c, relative to the edge lengths: +1 is a right-angle left turn.
double turn(const Vec2d& a, const Vec2d& b, const Vec2d& c) {
  const double len = (b - a).norm() * (c - b).norm();
  return len > 0 ? cross(b - a, c - b) / len : 0.0;
}

bool inside_triangle(const Vec2d& p, const Vec2d& a, const Vec2d& b, const Vec2d& c) {
  return cross(b - a, p - a) >= 0 && cross(c - b, p - b) >= 0 && cross(a - c, p - c) >= 0;
}

void fan(const std::vector<uint32_t>& polygon, std::vector<std::array<uint32_t, 3>>& out) {
  for (size_t i = 1; i + 1 < polygon.size(); ++i) out.push_back({polygon[0], polygon[i], polygon[i + 1]});
}

}  // namespace

PolygonKind triangulate_polygon(const std::vector<Vec3>& positions, const std::vector<uint32_t>& polygon,
                                std::vector<std::array<uint32_t, 3>>& out) {
  const size_t n = polygon.size();
  if (n == 3) {
    out.push_back({polygon[0], polygon[1], polygon[2]});
    return PolygonKind::kConvex;
  }
  // Newell's normal: the best-fit plane of a possibly non-planar polygon, facing its front side.
  Vec3d normal = Vec3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Vec3d a = positions[polygon[i]].cast<double>(), b = positions[polygon[(i + 1) % n]].cast<double>();
    normal +=
        Vec3d((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()), (a.x() - b.x()) * (a.y() + b.y()));
  }
  if (!(normal.norm() > 0)) {
    fan(polygon, out);
    return PolygonKind::kConvex;  // degenerate: nothing better to do
  }
  normal.normalize();
  // 2D coordinates in the plane, oriented so the polygon winds counter-clockwise.
  const Vec3d u = normal.unitOrthogonal(), v = normal.cross(u);
  std::vector<Vec2d> p(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3d q = positions[polygon[i]].cast<double>();
    p[i] = Vec2d(q.dot(u), q.dot(v));
  }
  constexpr double kReflex = -1e-3;  // turns this close to straight count as convex (noise, flat quads)
  bool convex = true;
  for (size_t i = 0; i < n && convex; ++i) convex = turn(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) >= kReflex;
  if (convex || n == 4) {
    fan(polygon, out);
    return convex ? PolygonKind::kConvex : PolygonKind::kNonConvexQuad;
  }
  std::vector<size_t> left(n);  // corners not yet clipped, in order
  for (size_t i = 0; i < n; ++i) left[i] = i;
  while (left.size() > 3) {
    const size_t m = left.size();
    bool clipped = false;
    for (size_t k = 0; k < m && !clipped; ++k) {
      const size_t a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
      if (turn(p[a], p[b], p[c]) <= 0) continue;  // reflex or straight: not an ear
      bool empty = true;
      for (size_t r : left)
        if (r != a && r != b && r != c && inside_triangle(p[r], p[a], p[b], p[c])) {
          empty = false;
          break;
        }
      if (!empty) continue;
      out.push_back({polygon[a], polygon[b], polygon[c]});
      left.erase(left.begin() + static_cast<long>(k));
      clipped = true;
    }
    if (!clipped) break;  // self-intersecting: fan what is left
  }
  for (size_t i = 1; i + 1 < left.size(); ++i)
    out.push_back({polygon[left[0]], polygon[left[i]], polygon[left[i + 1]]});
  return PolygonKind::kEarClipped;
}

}  // namespace rigless
