#include "collapse_edges.h"

#include <algorithm>
#include <queue>
#include <tuple>

namespace rigless {

void collapse_edges(std::vector<Vec3>& V, std::vector<std::array<uint32_t, 3>>& F, int target_triangles,
                    const std::function<Vec3(const Vec3&)>& place) {
  std::vector<std::vector<int>> faces_of(V.size());  // faces around each vertex (alive ones)
  std::vector<bool> face_alive(F.size(), true), vertex_alive(V.size(), true);
  for (size_t f = 0; f < F.size(); ++f)
    for (uint32_t v : F[f]) faces_of[v].push_back(static_cast<int>(f));
  int alive = static_cast<int>(F.size());

  using Edge = std::tuple<float, uint32_t, uint32_t>;  // squared length, endpoints
  std::priority_queue<Edge, std::vector<Edge>, std::greater<Edge>> queue;
  for (const auto& t : F)
    for (int k = 0; k < 3; ++k)
      if (t[k] < t[(k + 1) % 3]) queue.emplace((V[t[k]] - V[t[(k + 1) % 3]]).squaredNorm(), t[k], t[(k + 1) % 3]);

  auto neighbours = [&](uint32_t v) {
    std::vector<uint32_t> out;
    for (int f : faces_of[v])
      for (uint32_t w : F[f])
        if (w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  };
  auto normal = [&](const std::array<uint32_t, 3>& t, uint32_t moved, const Vec3& p) {
    Vec3 q[3];
    for (int k = 0; k < 3; ++k) q[k] = t[k] == moved ? p : V[t[k]];
    return Vec3((q[1] - q[0]).cross(q[2] - q[0]));
  };

  while (alive > target_triangles && !queue.empty()) {
    auto [length2, u, v] = queue.top();
    queue.pop();
    if (!vertex_alive[u] || !vertex_alive[v]) continue;
    if ((V[u] - V[v]).squaredNorm() != length2) continue;  // stale: re-queued when it changed
    std::vector<int> shared;
    for (int f : faces_of[u])
      if (std::find(F[f].begin(), F[f].end(), v) != F[f].end()) shared.push_back(f);
    if (shared.size() != 2) continue;  // not an edge any more
    const std::vector<uint32_t> nu = neighbours(u), nv = neighbours(v);
    std::vector<uint32_t> common;
    std::set_intersection(nu.begin(), nu.end(), nv.begin(), nv.end(), std::back_inserter(common));
    if (common.size() != 2) continue;  // link condition: collapsing would pinch the surface

    const Vec3 p = place(0.5f * (V[u] + V[v]));
    bool flips = false;
    for (uint32_t w : {u, v})
      for (int f : faces_of[w]) {
        if (f == shared[0] || f == shared[1]) continue;
        const Vec3 before = normal(F[f], w, V[w]), after = normal(F[f], w, p);
        if (after.dot(before) <= 0.2f * after.norm() * before.norm()) flips = true;
      }
    if (flips) continue;

    for (int f : shared) {
      face_alive[f] = false;
      for (uint32_t w : F[f]) {
        auto& list = faces_of[w];
        list.erase(std::remove(list.begin(), list.end(), f), list.end());
      }
    }
    alive -= 2;
    for (int f : faces_of[v]) {
      for (uint32_t& w : F[f])
        if (w == v) w = u;
      faces_of[u].push_back(f);
    }
    faces_of[v].clear();
    vertex_alive[v] = false;
    V[u] = p;
    for (uint32_t w : neighbours(u)) queue.emplace((V[u] - V[w]).squaredNorm(), std::min(u, w), std::max(u, w));
  }

  std::vector<uint32_t> remap(V.size(), UINT32_MAX);
  std::vector<Vec3> kept;
  std::vector<std::array<uint32_t, 3>> kept_faces;
  for (size_t f = 0; f < F.size(); ++f) {
    if (!face_alive[f]) continue;
    for (uint32_t& w : F[f]) {
      if (remap[w] == UINT32_MAX) {
        remap[w] = static_cast<uint32_t>(kept.size());
        kept.push_back(V[w]);
      }
      w = remap[w];
    }
    kept_faces.push_back(F[f]);
  }
  V.swap(kept);
  F.swap(kept_faces);
}

}  // namespace rigless
