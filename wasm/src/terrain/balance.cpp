#include "balance.h"

#include <algorithm>

#include "spring.h"

namespace rigless {

void balance_offsets(const std::vector<Vec3>& hip, const std::vector<float>& root_offset, const CaptureFloor& floor,
                     const Ground& ground, const ProjectOptions& project, const std::vector<std::vector<Vec3>>& ankle,
                     const std::vector<std::vector<int>>& pivot, float gain, float halflife, float fps,
                     std::vector<Vec3>& out_shift) {
  const int n = static_cast<int>(hip.size());
  const int half = std::max(1, static_cast<int>(0.25f * fps));
  std::vector<float> sx(n, 0.0f), sz(n, 0.0f);
  float held = 0.0f;
  for (int f = 0; f < n; ++f) {
    float sum = 0.0f;
    int count = 0;
    for (size_t l = 0; l < ankle.size(); ++l) {
      if (pivot[l][f] < 0) continue;
      const Vec3& a = ankle[l][f];
      const GroundHit h = project_to_ground(ground, a, project);
      if (!h.hit) continue;
      sum += h.point.y() - floor.height(a);
      ++count;
    }
    if (count) held = sum / count - root_offset[f];
    Vec3 v = hip[std::min(n - 1, f + half)] - hip[std::max(0, f - half)];
    v.y() = 0.0f;
    const float speed = v.norm() * fps / (std::min(n - 1, f + half) - std::max(0, f - half) + 1e-6f);
    const Vec3 heading = speed > 0.1f ? Vec3(v / v.norm()) : Vec3::Zero();
    sx[f] = gain * held * heading.x();
    sz[f] = gain * held * heading.z();
  }
  std::vector<float> fx, fz;
  spring_filter(sx, halflife, 1.0f / fps, fx);
  spring_filter(sz, halflife, 1.0f / fps, fz);
  out_shift.resize(n);
  for (int f = 0; f < n; ++f) out_shift[f] = Vec3(fx[f], 0.0f, fz[f]);
}

}  // namespace rigless
