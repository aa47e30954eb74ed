#include "collapse_edges.h"

#include <algorithm>

namespace rigless {

void collapse_edges(std::vector<Vec3>& V, std::vector<std::array<uint32_t, 3>>& F, int target_triangles,
                    const std::function<Vec3(const Vec3&)>& place) {
  std::vector<std::vector<int>> faces_of(V.size());  // faces around each vertex (alive ones)
  std::vector<bool> face_alive(F.size(), true);
  for (size_t f = 0; f < F.size(); ++f)
    for (uint32_t v : F[f]) faces_of[v].push_back(static_cast<int>(f));
  int alive = static_cast<int>(F.size());

  std::vector<uint32_t> nu, nv, common;
  auto neighbours = [&](uint32_t v, std::vector<uint32_t>& out) {
    out.clear();
    for (int f : faces_of[v])
      for (uint32_t w : F[f])
        if (w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  };
  auto normal = [&](const std::array<uint32_t, 3>& t, uint32_t moved, const Vec3& p) {
    Vec3 q[3];
    for (int k = 0; k < 3; ++k) q[k] = t[k] == moved ? p : V[t[k]];
    return Vec3((q[1] - q[0]).cross(q[2] - q[0]));
  };

  // Passes over the edges sorted by length: each pass collapses from the shortest quarter,
  // skipping edges next to a vertex already moved in this pass (their lengths are stale).
  struct Edge {
    float length2;
    uint32_t u, v;
    bool operator<(const Edge& o) const {
      return length2 != o.length2 ? length2 < o.length2 : u != o.u ? u < o.u : v < o.v;
    }
  };
  std::vector<Edge> edges;
  std::vector<bool> touched(V.size());
  while (alive > target_triangles) {
    edges.clear();
    for (size_t f = 0; f < F.size(); ++f)
      if (face_alive[f])
        for (int k = 0; k < 3; ++k) {
          const uint32_t a = F[f][k], b = F[f][(k + 1) % 3];
          if (a < b) edges.push_back({(V[a] - V[b]).squaredNorm(), a, b});
        }
    const auto quarter = edges.begin() + edges.size() / 4;
    std::nth_element(edges.begin(), quarter, edges.end());
    std::sort(edges.begin(), quarter);
    std::fill(touched.begin(), touched.end(), false);
    int collapsed = 0;
    for (auto e = edges.begin(); e != quarter && alive > target_triangles; ++e) {
      const uint32_t u = e->u, v = e->v;
      if (touched[u] || touched[v]) continue;
      int shared[2], n_shared = 0;
      for (int f : faces_of[u])
        if (std::find(F[f].begin(), F[f].end(), v) != F[f].end() && n_shared < 2) shared[n_shared++] = f;
      if (n_shared != 2) continue;
      neighbours(u, nu);
      neighbours(v, nv);
      common.clear();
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
      V[u] = p;
      for (uint32_t w : nu) touched[w] = true;
      for (uint32_t w : nv) touched[w] = true;
      touched[u] = touched[v] = true;
      ++collapsed;
    }
    if (collapsed == 0) break;  // nothing left that can be collapsed safely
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
