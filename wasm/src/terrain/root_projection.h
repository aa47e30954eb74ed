// Root projection (§4.1.1): the hips follow the new ground as they followed the capture floor,
// with the projected height smoothed by a critically damped spring [Clavet 2016] so stairs give
// a ramp, not a jump. The clip's own vertical bob rides on top, unchanged.
#pragma once
#include <vector>

#include "../ground/ground.h"
#include "capture_floor.h"

namespace rigless {

// hip  #frames model positions of the hip joint. out_offset  #frames vertical offsets to add to
// the hips: spring_filter(ground height - capture floor height under the hip). The first
// ground is searched from the hips down (so a start over raised ground is lifted onto it), the
// later ones around the floor point raised by the last found height. Where the ray finds no
// ground the last found height is held (the first found one before it). Returns the frames on
// which the ray found no ground.
std::vector<int> root_offsets(const std::vector<Vec3>& hip, const CaptureFloor& floor, const Ground& ground,
                              const ProjectOptions& project, float halflife, float fps, std::vector<float>& out_offset);

}  // namespace rigless
