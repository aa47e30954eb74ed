#include "root_projection.h"

#include "spring.h"

namespace rigless {

std::vector<int> root_offsets(const std::vector<Vec3>& hip, const CaptureFloor& floor, const Ground& ground,
                              const ProjectOptions& project, float halflife, float fps,
                              std::vector<float>& out_offset) {
  std::vector<float> raw(hip.size(), 0.0f);
  float held = 0.0f;
  int first_hit = -1;
  std::vector<int> missed;
  for (size_t f = 0; f < hip.size(); ++f) {
    // The window is centred where the hip's floor point lies on the ground found last frame,
    // so it follows a climb of any height and still picks the path under a bridge.
    const Vec3 on_floor(hip[f].x(), floor.height(hip[f]), hip[f].z());
    GroundHit h = project_to_ground(ground, on_floor + Vec3(0, held, 0), project);
    // Before any ground is found the height under the floor point is unknown: the hips may
    // stand over raised ground (a clip placed mid-stairs), so the first search starts from the
    // hips, the highest ground under them; then around the floor point as before.
    if (first_hit < 0) {
      const GroundHit from_hip = project_to_ground(ground, hip[f], project);
      if (from_hip.hit) h = from_hip;
    }
    if (h.hit) {
      held = h.point.y() - on_floor.y();
      if (first_hit < 0) first_hit = static_cast<int>(f);
    } else {
      missed.push_back(static_cast<int>(f));
    }
    raw[f] = held;
  }
  for (int f = 0; f < first_hit; ++f) raw[f] = raw[first_hit];
  spring_filter(raw, halflife, 1.0f / fps, out_offset);
  return missed;
}

}  // namespace rigless
