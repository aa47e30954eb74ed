// The built-in walk: a clip for the mannequin skeleton, made from planned foot trajectories
// (foot_plan.h), a bobbing and swaying pelvis, and an analytic two-bone leg solve.
#pragma once
#include "../core/clip.h"

namespace rigless {

struct WalkParams {
  float fps = 30.0f;
  float duration = 4.0f;  // seconds: 4 gait cycles, 8 steps
  float speed = 1.4f;     // average forward (+Z) speed of the root, m/s
  float cycle = 1.0f;     // gait cycle duration, seconds (stride = speed * cycle)
};

// skeleton: made by mannequin_skeleton(). Root (Hips) motion is kept in the clip.
Clip walk_clip(const Skeleton& skeleton, const WalkParams& params = {});

}  // namespace rigless
