// Bounding-volume tree over triangles for ray casts that visit O(log #F) nodes instead of
// testing every triangle.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../core/transform.h"

namespace rigless {

struct AabbNode {
  Vec3 lo, hi;    // box of everything below this node
  int left = -1;  // child node indices, -1 for a leaf
  int right = -1;
  int first = 0;  // leaf: triangles order[first, first + count)
  int count = 0;
};

struct AabbTree {
  std::vector<AabbNode> nodes;  // nodes[0] is the root; empty tree for no triangles
  std::vector<int> order;       // #F triangle indices, grouped by leaf
};

// V  #V positions, F  #F triangles (indices into V). Splits at the median centroid along the
// longest axis down to leaves of at most 4 triangles. Boxes are a little larger than their
// triangles, so that no cast misses a triangle the hit test's edge tolerance would accept.
void build_aabb_tree(const std::vector<Vec3>& V, const std::vector<std::array<uint32_t, 3>>& F, AabbTree& out);

struct RayHit {
  bool hit = false;
  float t = 0.0f;     // distance along the (unit) direction
  int triangle = -1;  // index into F
  int nodes_visited = 0;
};

// Moller-Trumbore, two-sided: the distance t along d (unit) to triangle abc, false on a miss.
inline bool ray_triangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c, float& t) {
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 p = d.cross(e2);
  const float det = e1.dot(p);
  if (std::fabs(det) < 1e-12f) return false;
  const float inv = 1.0f / det;
  const Vec3 s = o - a;
  const float u = s.dot(p) * inv;
  if (u < -1e-6f || u > 1.0f + 1e-6f) return false;
  const Vec3 q = s.cross(e1);
  const float v = d.dot(q) * inv;
  if (v < -1e-6f || u + v > 1.0f + 1e-6f) return false;
  t = e2.dot(q) * inv;
  return true;
}

// Whether a hit at t on `triangle` beats `best` (found so far at best_t, or t_max before any
// hit): nearer, or as near on a lower triangle index, so that a ray along the edge of two
// triangles names the same one whatever order they were tested in.
inline bool nearer_hit(float t, int triangle, float best_t, const RayHit& best) {
  return t < best_t || (t == best_t && (!best.hit || triangle < best.triangle));
}

// Nearest hit with t in [0, t_max] of the ray origin + t * direction (direction unit length),
// ties to the lowest triangle index; triangles are two-sided.
RayHit ray_cast(const AabbTree& tree, const std::vector<Vec3>& V, const std::vector<std::array<uint32_t, 3>>& F,
                const Vec3& origin, const Vec3& direction, float t_max);

}  // namespace rigless
