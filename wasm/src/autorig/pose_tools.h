// The pre-roll pose tools of seed section 5.2.3 on key poses of the auto-rig skeleton:
// Pose Interpolate (key poses between two skeletons: slerp of local rotations, lerp of local
// translations, which moves the root along the straight path), Pose Replace, Pose Fix, and the
// per-frame sampling Mesh Deform needs.
#pragma once
#include <vector>

#include "../core/transform.h"

namespace rigless::autorig {

struct KeyPose {
  float frame = 0;               // position on the pre-roll timeline
  std::vector<Transform> local;  // #J local transforms
};

// a, b  #J local poses at frames 0 and `frames`; count >= 2 keys evenly spaced over the duration
// (the first is a, the last b); out  #count keys.
void pose_interpolate(const std::vector<Transform>& a, const std::vector<Transform>& b, int count, float frames,
                      std::vector<KeyPose>& out);

// The pose at a frame between the keys (sorted by frame), interpolated as pose_interpolate does;
// clamped to the first and last key. out  #J.
void sample_key_poses(const std::vector<KeyPose>& keys, float frame, std::vector<Transform>& out);

// Pose Fix: turns joint `joint` of the pose by `rotation_local`, expressed in the joint's own
// frame (applied after its local rotation); its children follow.
void pose_fix(std::vector<Transform>& local, int joint, const Quat& rotation_local);

}  // namespace rigless::autorig
