#include "aabb_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rigless {
namespace {

constexpr int kLeafSize = 4;

struct Builder {
  const std::vector<Vec3>& V;
  const std::vector<std::array<uint32_t, 3>>& F;
  std::vector<Vec3> centroid;
  AabbTree& tree;

  int build(int first, int count) {
    const int index = static_cast<int>(tree.nodes.size());
    tree.nodes.emplace_back();
    Vec3 lo = Vec3::Constant(std::numeric_limits<float>::max()), hi = -lo;
    Vec3 clo = lo, chi = hi;
    for (int i = first; i < first + count; ++i) {
      const auto& f = F[tree.order[i]];
      for (uint32_t v : f) {
        lo = lo.cwiseMin(V[v]);
        hi = hi.cwiseMax(V[v]);
      }
      clo = clo.cwiseMin(centroid[tree.order[i]]);
      chi = chi.cwiseMax(centroid[tree.order[i]]);
    }
    const float pad = 1e-5f * (1.0f + (hi - lo).maxCoeff() + hi.cwiseAbs().cwiseMax(lo.cwiseAbs()).maxCoeff());
    tree.nodes[index].lo = lo - Vec3::Constant(pad);
    tree.nodes[index].hi = hi + Vec3::Constant(pad);
    if (count <= kLeafSize) {
      tree.nodes[index].first = first;
      tree.nodes[index].count = count;
      return index;
    }
    int axis = 0;
    (chi - clo).maxCoeff(&axis);
    const int half = count / 2;
    std::nth_element(tree.order.begin() + first, tree.order.begin() + first + half, tree.order.begin() + first + count,
                     [&](int a, int b) { return centroid[a][axis] < centroid[b][axis]; });
    const int left = build(first, half);
    const int right = build(first + half, count - half);
    tree.nodes[index].left = left;
    tree.nodes[index].right = right;
    return index;
  }
};

// A ray and what every box test of it reuses: 1 / direction, and which axes it runs parallel to
// (1 / direction infinite there, where the slab test would compute 0 * inf).
struct Ray {
  Vec3 origin, inv_dir;
  bool parallel[3];
};

// Slab test; returns the entry distance or +inf when the ray misses the box within t_max.
float box_entry(const AabbNode& n, const Ray& r, float t_max) {
  float t0 = 0.0f, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    if (r.parallel[a]) {  // inside the slab or not at all
      if (r.origin[a] < n.lo[a] || r.origin[a] > n.hi[a]) return std::numeric_limits<float>::infinity();
      continue;
    }
    float near = (n.lo[a] - r.origin[a]) * r.inv_dir[a];
    float far = (n.hi[a] - r.origin[a]) * r.inv_dir[a];
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1) return std::numeric_limits<float>::infinity();
  }
  return t0;
}

}  // namespace

void build_aabb_tree(const std::vector<Vec3>& V, const std::vector<std::array<uint32_t, 3>>& F, AabbTree& out) {
  out.nodes.clear();
  out.order.resize(F.size());
  for (size_t i = 0; i < F.size(); ++i) out.order[i] = static_cast<int>(i);
  if (F.empty()) return;
  Builder b{V, F, {}, out};
  b.centroid.resize(F.size());
  for (size_t i = 0; i < F.size(); ++i) b.centroid[i] = (V[F[i][0]] + V[F[i][1]] + V[F[i][2]]) / 3.0f;
  out.nodes.reserve(2 * F.size() / kLeafSize + 2);
  b.build(0, static_cast<int>(F.size()));
}

RayHit ray_cast(const AabbTree& tree, const std::vector<Vec3>& V, const std::vector<std::array<uint32_t, 3>>& F,
                const Vec3& origin, const Vec3& direction, float t_max) {
  RayHit best;
  if (tree.nodes.empty()) return best;
  Ray ray{origin, direction.cwiseInverse(), {}};
  for (int a = 0; a < 3; ++a) ray.parallel[a] = !std::isfinite(ray.inv_dir[a]);
  float best_t = t_max;
  // Each stacked node keeps its entry distance: a box entered before best_t shrank below it is
  // skipped without testing it again (its entry does not depend on t_max).
  struct Pending {
    int node;
    float entry;
  };
  Pending stack[64];
  int top = 0;
  stack[top++] = {0, box_entry(tree.nodes[0], ray, best_t)};
  while (top > 0) {
    const Pending p = stack[--top];
    const AabbNode& n = tree.nodes[p.node];
    ++best.nodes_visited;
    if (p.entry > best_t) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const auto& f = F[tree.order[i]];
        float t;
        if (ray_triangle(origin, direction, V[f[0]], V[f[1]], V[f[2]], t) && t >= 0.0f &&
            nearer_hit(t, tree.order[i], best_t, best)) {
          best_t = t;
          best.hit = true;
          best.t = t;
          best.triangle = tree.order[i];
        }
      }
      continue;
    }
    // Visit the nearer child first so far boxes are culled by the shrinking best_t.
    const float tl = box_entry(tree.nodes[n.left], ray, best_t);
    const float tr = box_entry(tree.nodes[n.right], ray, best_t);
    if (top + 2 > 64) continue;  // depth is ~log2(#F / 4): never reached below 2^60 triangles
    if (tl <= tr) {
      if (tr <= best_t) stack[top++] = {n.right, tr};
      if (tl <= best_t) stack[top++] = {n.left, tl};
    } else {
      if (tl <= best_t) stack[top++] = {n.left, tl};
      if (tr <= best_t) stack[top++] = {n.right, tr};
    }
  }
  return best;
}

}  // namespace rigless
