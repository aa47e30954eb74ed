// The built-in mannequin's skeleton: CMU (MotionBuilder) joint names plus explicit foot points
// (heel, ball, toe tip) so footstep tools have joints that touch the ground.
#pragma once
#include "../core/skeleton.h"

namespace rigless {

// Metres, +Y up, facing +Z (the figure's left is +X), 1.75 m tall, A-pose rest (arms 45° below
// horizontal). Rest rotations are identity: the pose is in the offsets, as in a CMU BVH.
// Heel, ball (LeftToeBase) and toe tip (LeftToe_End) lie on the ground plane y = 0 at rest.
Skeleton mannequin_skeleton();

}  // namespace rigless
