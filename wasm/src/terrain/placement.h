// Lays a generated ground along the path a clip walks, so stairs or a slope start ahead of it.
#pragma once
#include <vector>

#include "../ground/presets.h"
#include "capture_floor.h"

namespace rigless {

// hip  #frames hip positions; first  first analysed frame. Sets preset.origin `ahead` metres
// along the walk from the hip's start, on the capture floor, and preset.heading along the walk
// (first to last frame; +Z for an in-place clip).
void place_preset_along_walk(const std::vector<Vec3>& hip, int first, const CaptureFloor& floor, float ahead,
                             GroundPreset& preset);

}  // namespace rigless
