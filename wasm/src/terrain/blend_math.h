// Small shared helpers of the foot stages: the blend curve and the ground's height under a point.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "../ground/ground.h"

namespace rigless {

// 0 at x <= 0, 1 at x >= 1, with zero slope at both ends.
inline float smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

// Ground height under p, searching the window around p; `fallback` when nothing is there.
inline float ground_y(const Ground& g, const Vec3& p, const ProjectOptions& o, float fallback, Vec3* normal = nullptr) {
  const GroundHit h = project_to_ground(g, p, o);
  if (normal) *normal = h.hit ? h.normal : Vec3::UnitY();
  return h.hit ? h.point.y() : fallback;
}

// Length along the ground of the path track[first] .. track[last].
inline float ground_travel(const std::vector<Vec3>& track, int first, int last) {
  float t = 0.0f;
  for (int f = std::max(first, 0); f < last; ++f)
    t += std::hypot(track[f + 1].x() - track[f].x(), track[f + 1].z() - track[f].z());
  return t;
}

}  // namespace rigless
