// Counter-balancing (the seed's future work, §4.1): where the feet that carry the body stand
// higher than the ground the root follows (stepping up), the hips shift forward along the walk so
// the body's weight goes over the supporting feet; stepping down they shift back. On flat ground
// or a uniform slope nothing moves.
#pragma once
#include <vector>

#include "../ground/ground.h"
#include "capture_floor.h"

namespace rigless {

// hip  #frames input hip positions; root_offset  #frames root projection offsets;
// ankle  #L x #frames ankle targets; pivot  #L x #frames locked point (-1 = foot up).
// out_shift  #frames horizontal hip shift = gain * (support ground offset - root offset) along
// the hips' walking direction, spring-smoothed (halflife, seconds).
void balance_offsets(const std::vector<Vec3>& hip, const std::vector<float>& root_offset, const CaptureFloor& floor,
                     const Ground& ground, const ProjectOptions& project, const std::vector<std::vector<Vec3>>& ankle,
                     const std::vector<std::vector<int>>& pivot, float gain, float halflife, float fps,
                     std::vector<Vec3>& out_shift);

}  // namespace rigless
