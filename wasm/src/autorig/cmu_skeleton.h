// The CMU motion-capture hierarchy without fingers (ASF joint names), parents first. A joint
// named after a bone sits at that bone's start, as in the CMU BVH conversions: lfemur at the hip,
// ltibia at the knee, lfoot at the ankle, lhumerus at the shoulder, lradius at the elbow.
#pragma once
#include <string>
#include <vector>

namespace rigless::autorig {

enum CmuJoint {
  kRoot,
  kLHipJoint,
  kLFemur,
  kLTibia,
  kLFoot,
  kLToes,
  kRHipJoint,
  kRFemur,
  kRTibia,
  kRFoot,
  kRToes,
  kLowerBack,
  kUpperBack,
  kThorax,
  kLowerNeck,
  kUpperNeck,
  kHead,
  kLClavicle,
  kLHumerus,
  kLRadius,
  kLWrist,
  kLHand,
  kRClavicle,
  kRHumerus,
  kRRadius,
  kRWrist,
  kRHand,
  kCmuJointCount
};

// #J names and parents (parents[i] < i).
const std::vector<std::string>& cmu_joint_names();
const std::vector<int>& cmu_joint_parents();

// The joint whose bone continues from `joint` (the child its bone points at), or -1 for a leaf.
int cmu_bone_child(int joint);

// The mirror joint (lfemur <-> rfemur); the joint itself on the midline.
int cmu_mirror(int joint);

}  // namespace rigless::autorig
