// Bounding-volume tree over triangles for ray casts that visit O(log #F) nodes instead of
// testing every triangle.
#pragma once
#include <array>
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
// longest axis down to leaves of at most 4 triangles.
void build_aabb_tree(const std::vector<Vec3>& V, const std::vector<std::array<uint32_t, 3>>& F, AabbTree& out);

struct RayHit {
  bool hit = false;
  float t = 0.0f;     // distance along the (unit) direction
  int triangle = -1;  // index into F
  int nodes_visited = 0;
};

// Nearest hit with t in [0, t_max] of the ray origin + t * direction (direction unit length);
// triangles are two-sided.
RayHit ray_cast(const AabbTree& tree, const std::vector<Vec3>& V, const std::vector<std::array<uint32_t, 3>>& F,
                const Vec3& origin, const Vec3& direction, float t_max);

}  // namespace rigless
