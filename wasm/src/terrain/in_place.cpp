#include "in_place.h"

#include <algorithm>

namespace rigless {

Vec3 in_place_velocity(const std::vector<std::vector<Vec3>>& tracks, const std::vector<Vec3>& hip, int first, float fps,
                       float leg_length) {
  const int n = static_cast<int>(hip.size());
  if (tracks.empty() || n - first < 3) return Vec3::Zero();
  Vec3 travel = hip.back() - hip[first];
  travel.y() = 0.0f;
  if (travel.norm() > leg_length) return Vec3::Zero();
  std::vector<float> vx, vz;
  for (int f = first + 1; f + 1 < n; ++f) {
    size_t low = 0;
    for (size_t k = 1; k < tracks.size(); ++k)
      if (tracks[k][f].y() < tracks[low][f].y()) low = k;
    const Vec3 v = (tracks[low][f + 1] - tracks[low][f - 1]) * (fps / 2.0f);
    vx.push_back(v.x());
    vz.push_back(v.z());
  }
  auto median = [](std::vector<float>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  return Vec3(-median(vx), 0.0f, -median(vz));
}

}  // namespace rigless
