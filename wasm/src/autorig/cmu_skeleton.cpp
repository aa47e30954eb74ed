#include "cmu_skeleton.h"

namespace rigless::autorig {

const std::vector<std::string>& cmu_joint_names() {
  static const std::vector<std::string> names = {
      "root",     "lhipjoint", "lfemur",    "ltibia",    "lfoot",     "ltoes",     "rhipjoint", "rfemur", "rtibia",
      "rfoot",    "rtoes",     "lowerback", "upperback", "thorax",    "lowerneck", "upperneck", "head",   "lclavicle",
      "lhumerus", "lradius",   "lwrist",    "lhand",     "rclavicle", "rhumerus",  "rradius",   "rwrist", "rhand"};
  return names;
}

const std::vector<int>& cmu_joint_parents() {
  static const std::vector<int> parents = {
      -1,         kRoot,     kLHipJoint, kLFemur,    kLTibia,    kLFoot,     kRoot,      kRHipJoint, kRFemur,
      kRTibia,    kRFoot,    kRoot,      kLowerBack, kUpperBack, kThorax,    kLowerNeck, kUpperNeck, kThorax,
      kLClavicle, kLHumerus, kLRadius,   kLWrist,    kThorax,    kRClavicle, kRHumerus,  kRRadius,   kRWrist};
  return parents;
}

int cmu_bone_child(int joint) {
  switch (joint) {
    case kRoot: return kLowerBack;
    case kThorax: return kLowerNeck;
    case kLToes:
    case kRToes:
    case kHead:
    case kLHand:
    case kRHand: return -1;
    default: return joint + 1;
  }
}

int cmu_mirror(int joint) {
  if (joint >= kLHipJoint && joint <= kLToes) return joint + 5;
  if (joint >= kRHipJoint && joint <= kRToes) return joint - 5;
  if (joint >= kLClavicle && joint <= kLHand) return joint + 5;
  if (joint >= kRClavicle && joint <= kRHand) return joint - 5;
  return joint;
}

}  // namespace rigless::autorig
