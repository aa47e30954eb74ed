// Which joints are feet: each leg's chain (upper leg, knee, ankle) and the points of its foot
// that touch the ground (heel/ankle, ball, toe), found from common naming schemes or given.
#pragma once
#include <string>
#include <vector>

#include "../core/skeleton.h"

namespace rigless {

enum class FootRole { heel, ball, toe };

struct FootPoint {
  std::string name;   // the joint's name, or "<ankle> heel (derived)"
  FootRole role = FootRole::heel;
  int joint = -1;     // joint it moves with
  Vec3 offset_local = Vec3::Zero();  // point in that joint's local frame (zero for a real joint)
  bool derived = false;              // not a joint of the skeleton: placed by derive_heel_points
};

struct Leg {
  int upper = -1;  // hip socket (thigh) joint: the chain's fixed base
  int knee = -1;
  int ankle = -1;
  std::vector<FootPoint> points;  // heel first, then ball, then toe
  float length = 0.0f;            // rest |knee - upper| + |ankle - knee|, metres
  // A foot that is a joint of its own, not the knee's child (a foot controller, as Blender IK
  // rigs export it: Quaternius' Foot.L beside UpperLeg.L > LowerLeg.L). The shin's end is then
  // the foot's rest position in the knee's frame.
  bool detached = false;
  Vec3 shin_end_local = Vec3::Zero();
};

struct FootMap {
  int hip = -1;           // the joint all legs hang from (their lowest common ancestor)
  std::vector<Leg> legs;  // 2 for a biped, 4 for a quadruped
  std::vector<std::string> notes;
};

// One foot given by joint names ("" for none); the chain is the ankle's parent and grandparent.
struct FootSpec {
  std::string ankle, heel, ball, toe;
};

// Maps feet from names: CMU MotionBuilder (LeftFoot, LeftToeBase, LeftToeBase_end), 3ds Max
// (LeftAnkle, LeftToe), DAZ (lFoot, lFoot_end), Mixamo (mixamorig:LeftFoot, LeftToeBase,
// LeftToe_End), the glTF samples (leg_joint_L_3 / _5, Fox b_LeftFoot01 / 02 and its front
// feet b_LeftHand), "...Heel" joints, detached foot controllers (Foot.L with a same-side
// LowerLeg.L elsewhere). `given` overrides the detection when non-empty.
// A missing heel gets a derived point under the ankle (see derive_heel_points), noted.
Status map_feet(const Skeleton& skeleton, const std::vector<FootSpec>& given, FootMap& out);

}  // namespace rigless
