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
  // Across: a spring. Height: the drop that puts every socket, moved across by the smoothed
  // offset, inside its sphere (the highest hip height each leg allows); those drops are eroded
  // (running minimum over 3r frames each side) and box-averaged three times over r frames: the
  // hips start dropping before the frame that needs it (the clip is baked, its future known),
  // never lower less than a frame needs, and as the three boxes make a C1 kernel (a quadratic
  // B-spline) the vertical acceleration is bounded by the drop's size over r², not by how
  // sharply the needed drop turns (two boxes: a kink per turn, the root steps of stairs
  // crossed at a slant). Then whatever a leg still misses beyond its stretch limit.
  const int r = static_cast<int>(std::lround(halflife * fps));
  const int passes = 3;
  std::vector<float> channel(n), smooth;
  for (int a : {0, 2}) {
    for (int f = 0; f < n; ++f) channel[f] = out_offset[f][a];
    spring_filter(channel, halflife, 1.0f / fps, smooth);
    for (int f = 0; f < n; ++f) out_offset[f][a] = smooth[f];
  }
  std::vector<float> need(n), y(n), tmp(n);
  for (int f = 0; f < n; ++f) {
    centres_at(f);
    float top = 0.0f;
    for (size_t i = 0; i < L; ++i) {
      const Vec3 v = out_offset[f] - centres[i];
      const float across = v.x() * v.x() + v.z() * v.z();
      top = std::min(top, centres[i].y() + std::sqrt(std::max(0.0f, radius[i] * radius[i] - across)));
    }
    need[f] = top;
  }
  for (int f = 0; f < n; ++f) {
    float m = 0.0f;
    for (int i = std::max(0, f - passes * r); i <= std::min(n - 1, f + passes * r); ++i) m = std::min(m, need[i]);
    y[f] = m;
  }
  for (int pass = 0; pass < passes && r > 0; ++pass) {
    for (int f = 0; f < n; ++f) {
      float sum = 0.0f;
      int count = 0;
      for (int i = std::max(0, f - r); i <= std::min(n - 1, f + r); ++i) sum += y[i], ++count;
      tmp[f] = sum / count;
    }
    y.swap(tmp);
  }
  for (int f = 0; f < n; ++f) {
    out_offset[f].y() = y[f];
    centres_at(f);
    out_offset[f] = into_spheres(centres, max_radius, out_offset[f]);
  }
}

}  // namespace rigless
