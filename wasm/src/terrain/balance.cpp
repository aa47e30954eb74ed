#include "balance.h"

#include <algorithm>

#include "spring.h"

namespace rigless {

Vec3 centre_of_mass_shift(const std::vector<Leg>& legs, const Vec3& d_hip, const std::vector<Vec3>& d_ankle,
                          const SegmentMasses& m) {
  const float legs_mass = (m.thigh + m.shank + m.foot) * static_cast<float>(legs.size());
  Vec3 d = std::max(0.0f, 1.0f - legs_mass) * d_hip;
  for (size_t l = 0; l < legs.size(); ++l) {
    const Vec3 d_knee = 0.5f * (d_hip + d_ankle[l]);
    d += m.thigh * ((1.0f - m.thigh_centre) * d_hip + m.thigh_centre * d_knee);
    d += m.shank * ((1.0f - m.shank_centre) * d_knee + m.shank_centre * d_ankle[l]);
    d += m.foot * d_ankle[l];
  }
  return d;
}

void balance_offsets(const BalanceInput& in, std::vector<Vec3>& out_shift) {
  const int n = static_cast<int>(in.hip.size());
  const size_t L = in.legs->size();
  const int half = std::max(1, static_cast<int>(0.25f * in.fps));
  // The share of the centre of mass one metre of hip shift moves (ankles held).
  const float follows = centre_of_mass_shift(*in.legs, Vec3::UnitX(), std::vector<Vec3>(L, Vec3::Zero())).x();
  std::vector<float> sx(n, 0.0f), sz(n, 0.0f);
  std::vector<Vec3> d_ankle(L);
  for (int f = 0; f < n; ++f) {
    for (size_t l = 0; l < L; ++l) d_ankle[l] = in.ankle_target[l][f] - in.ankle_input[l][f];
    const int a = std::max(0, f - half), b = std::min(n - 1, f + half);
    Vec3 v = in.hip[b] - in.hip[a];
    v.y() = 0.0f;
    const float speed = v.norm() * in.fps / (b - a + 1e-6f);
    const Vec3 heading = speed > 0.1f ? Vec3(v / v.norm()) : Vec3::Zero();
    // How much higher the root's ground lies ahead than behind, over the half second about f.
    const float rise = in.root_offset[b] - in.root_offset[a];
    const Vec3 want = in.gain * rise * heading;
    const Vec3 have = centre_of_mass_shift(*in.legs, in.hip_shift[f], d_ankle);
    const Vec3 shift = (want - have) / std::max(follows, 0.1f);
    sx[f] = shift.x();
    sz[f] = shift.z();
  }
  std::vector<float> fx, fz;
  spring_filter(sx, in.halflife, 1.0f / in.fps, fx);
  spring_filter(sz, in.halflife, 1.0f / in.fps, fz);
  out_shift.resize(n);
  for (int f = 0; f < n; ++f) out_shift[f] = Vec3(fx[f], 0.0f, fz[f]);
}

}  // namespace rigless
