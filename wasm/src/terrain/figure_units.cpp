#include "figure_units.h"

#include <cmath>

namespace rigless {

float figure_metres_per_unit(const FootMap& feet) {
  if (feet.legs.empty()) return 1.0f;
  float sum = 0.0f;
  for (const Leg& l : feet.legs) sum += l.length;
  const float leg = sum / static_cast<float>(feet.legs.size());
  if (!(leg > 0.0f) || !std::isfinite(leg)) return 1.0f;
  float s = 1.0f;
  for (int i = 0; i < 6 && leg * s >= 2.0f; ++i) s *= 0.1f;
  for (int i = 0; i < 6 && leg * s < 0.1f; ++i) s *= 10.0f;
  return s;
}

void scale_skeleton(Skeleton& skeleton, float s) {
  for (Transform& t : skeleton.rest_local) t.translation *= s;
}

void scale_clip(Clip& clip, float s) {
  for (Transform& t : clip.local) t.translation *= s;
}

void scale_ground(const Ground& ground, float s, Ground& out) {
  out.positions = ground.positions;
  for (Vec3& p : out.positions) p *= s;
  out.triangles = ground.triangles;
  index_ground(out);
}

}  // namespace rigless
