#include "hip_target.h"

#include <algorithm>
#include <cmath>

#include "spring.h"

namespace rigless {

Vec3 into_spheres(const std::vector<Vec3>& centres, const std::vector<float>& radius, Vec3 d) {
  // Alternating projections converge into the intersection of convex sets; starting from the
  // current offset keeps the move short. 32 rounds settle two or four spheres well below 0.1 mm.
  for (int round = 0; round < 32; ++round) {
    bool inside = true;
    for (size_t i = 0; i < centres.size(); ++i) {
      const Vec3 v = d - centres[i];
      const float len = v.norm();
      if (len > radius[i] * (1.0f + 1e-5f)) {
        d = centres[i] + v * (radius[i] / len);
        inside = false;
      }
    }
    if (inside) break;
  }
  return d;
}

void hip_offsets(const std::vector<std::vector<Vec3>>& sockets, const std::vector<std::vector<Vec3>>& targets,
                 const std::vector<float>& radius, const std::vector<float>& max_radius, float halflife, float fps,
                 std::vector<Vec3>& out_offset) {
  const size_t L = sockets.size();
  const int n = L ? static_cast<int>(sockets[0].size()) : 0;
  out_offset.assign(n, Vec3::Zero());
  std::vector<Vec3> centres(L);
  auto centres_at = [&](int f) {
    for (size_t i = 0; i < L; ++i) centres[i] = targets[i][f] - sockets[i][f];
  };
  for (int f = 0; f < n; ++f) {
    centres_at(f);
    out_offset[f] = into_spheres(centres, radius, Vec3::Zero());
  }
  // Height: the drops are eroded (running minimum over 2r frames) and then box-averaged twice
  // over r frames, which ramps them in and out smoothly and never lowers the hips less than a
  // frame needs. Across: a spring. Then whatever a leg still misses beyond its stretch limit.
  const int r = static_cast<int>(std::lround(halflife * fps));
  std::vector<float> y(n), tmp(n);
  for (int f = 0; f < n; ++f) y[f] = out_offset[f].y();
  for (int f = 0; f < n && r > 0; ++f) {
    float m = 0.0f;
    for (int i = std::max(0, f - 2 * r); i <= std::min(n - 1, f + 2 * r); ++i) m = std::min(m, out_offset[i].y());
    y[f] = m;
  }
  for (int pass = 0; pass < 2 && r > 0; ++pass) {
    for (int f = 0; f < n; ++f) {
      float sum = 0.0f;
      int count = 0;
      for (int i = std::max(0, f - r); i <= std::min(n - 1, f + r); ++i) sum += y[i], ++count;
      tmp[f] = sum / count;
    }
    y.swap(tmp);
  }
  std::vector<float> channel(n), smooth;
  for (int a : {0, 2}) {
    for (int f = 0; f < n; ++f) channel[f] = out_offset[f][a];
    spring_filter(channel, halflife, 1.0f / fps, smooth);
    for (int f = 0; f < n; ++f) out_offset[f][a] = smooth[f];
  }
  for (int f = 0; f < n; ++f) {
    out_offset[f].y() = y[f];
    centres_at(f);
    out_offset[f] = into_spheres(centres, max_radius, out_offset[f]);
  }
}

}  // namespace rigless
