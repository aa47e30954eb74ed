// Stage 8 for a leg whose foot is a joint of its own (Leg::detached): the foot joint is put on
// its target, and the upper and lower leg turn, two-bone IK in the leg's current bend plane,
// so the shin's end meets the foot (as far as the leg reaches).
#pragma once
#include <vector>

#include "../core/skeleton.h"
#include "feet.h"

namespace rigless {

// local  #J pose, changed in place (foot, upper and lower leg); model  #J its model matrices
// (recomputed). ankle_target / ankle_rotation: the foot's model-space target.
void place_detached_leg(const Skeleton& skeleton, const Leg& leg, const Vec3& ankle_target, const Quat& ankle_rotation,
                        std::vector<Transform>& local, std::vector<Mat4>& model);

}  // namespace rigless
