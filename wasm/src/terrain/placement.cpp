#include "placement.h"

#include <cmath>

namespace rigless {

void place_preset_along_walk(const std::vector<Vec3>& hip, int first, const CaptureFloor& floor, float ahead,
                             GroundPreset& preset) {
  if (hip.empty()) return;
  first = std::min<int>(first, static_cast<int>(hip.size()) - 1);
  Vec3 dir = hip.back() - hip[first];
  dir.y() = 0.0f;
  dir = dir.norm() > 0.2f ? Vec3(dir.normalized()) : Vec3::UnitZ();
  Vec3 o = hip[first] + dir * ahead;
  o.y() = floor.height(o);
  preset.origin = o;
  preset.heading = std::atan2(dir.x(), dir.z());
}

}  // namespace rigless
