#include "hip_target.h"

#include <algorithm>
#include <cmath>

#include "smooth_below.h"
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

void hip_offsets(const HipReach& in, std::vector<Vec3>& out_offset) {
  const size_t L = in.sockets.size();
  const int n = L ? static_cast<int>(in.sockets[0].size()) : 0;
  out_offset.assign(n, Vec3::Zero());
  std::vector<Vec3> centres(L);
  auto centres_at = [&](int f) {
    for (size_t i = 0; i < L; ++i) centres[i] = in.targets[i][f] - in.sockets[i][f];
  };
  for (int f = 0; f < n; ++f) {
    centres_at(f);
    out_offset[f] = into_spheres(centres, in.radius, Vec3::Zero());
  }
  std::vector<float> channel(n), smooth;
  for (int a : {0, 2}) {
    for (int f = 0; f < n; ++f) channel[f] = out_offset[f][a];
    spring_filter(channel, in.halflife, 1.0f / in.fps, smooth);
    for (int f = 0; f < n; ++f) out_offset[f][a] = smooth[f];
  }
  std::vector<float> ceiling(n), none(n, 0.0f);
  for (int f = 0; f < n; ++f) {
    centres_at(f);
    float top = 0.0f;
    for (size_t i = 0; i < L; ++i) {
      const Vec3 v = out_offset[f] - centres[i];
      const float across = v.x() * v.x() + v.z() * v.z(), r = in.bent[i][f];
      top = std::min(top, centres[i].y() + std::sqrt(std::max(0.0f, r * r - across)));
    }
    ceiling[f] = top;
  }
  // Stiffer until the drop's vertical acceleration is within its budget.
  const double frames = static_cast<double>(in.halflife) * in.fps;  // 0: no smoothing
  double stiffness = frames * frames * frames * frames;
  std::vector<float> drop;
  for (int round = 0; round < 10 && (round == 0 || stiffness > 0.0); ++round, stiffness *= 4.0) {
    drop = smooth_below(none, ceiling, stiffness);
    float accel = 0.0f;
    for (int f = 1; f + 1 < n; ++f) accel = std::max(accel, std::fabs(drop[f + 1] - 2.0f * drop[f] + drop[f - 1]));
    if (accel <= in.max_accel) break;
  }
  for (int f = 0; f < n; ++f) {
    out_offset[f].y() = drop[f];
    centres_at(f);
    out_offset[f] = into_spheres(centres, in.max_radius, out_offset[f]);
  }
}

}  // namespace rigless
