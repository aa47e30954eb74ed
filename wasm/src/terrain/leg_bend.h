// Two-bone leg IK in the leg's bend plane: the knee bends so the end of the lower leg lies as far
// from the hip socket as its target, then the upper leg turns it onto the target. Places a
// detached foot's leg (detached_leg.h) and finishes a leg FABRIK left short: from a nearly
// straight input leg (heel strike) it closes in slowly, and 32 iterations left an ankle up to
// 2.7 cm below its target (the crowd agents sinking on bumps).
#pragma once
#include <vector>

#include "../core/skeleton.h"
#include "feet.h"

namespace rigless {

// local  #J pose, the knee's rotation changed in place; model  #J its model matrices
// (recomputed). end_knee  the lower leg's end in the knee's frame (the ankle's local
// translation, or Leg::shin_end_local). The knee turns about the thigh x shin normal (a straight
// leg: thigh x the direction to `target`) until the end lies as far from the upper leg joint as
// `target` does, as far as the bones reach; nothing changes when no bend plane is defined.
void bend_knee_to(const Skeleton& skeleton, const Leg& leg, const Vec3& end_knee, const Vec3& target,
                  std::vector<Transform>& local, std::vector<Mat4>& model);

// bend_knee_to, then the upper leg turns by the smallest rotation that puts the end on the line
// to `target` (on it when the bones reach). Same arrays.
void reach_two_bone(const Skeleton& skeleton, const Leg& leg, const Vec3& end_knee, const Vec3& target,
                    std::vector<Transform>& local, std::vector<Mat4>& model);

}  // namespace rigless
