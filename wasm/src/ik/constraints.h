// Joint limits for IK (SAUCE D5.9 §4.2.2): twist, swing as an irregular ellipse from 4 angles,
// hinge, and bone length. A limit acts on the joint's rotation relative to its rest local
// rotation, d = rest_local.rotation^-1 * local.rotation, expressed in the joint's own frame, so
// the limits mean the same on glTF, Mixamo and BVH rigs whatever their bone axis convention.
#pragma once
#include <string>

#include "../core/skeleton.h"
#include "../core/status.h"

namespace rigless {

// The bone axis and swing basis of a joint, in the joint's local frame, from the rest pose.
struct JointFrame {
  Vec3 axis = Vec3::UnitY();  // parent → child direction: mean direction to the children's rest offsets;
                              // a leaf uses its incoming bone (its own offset, in its frame)
  Vec3 u = Vec3::UnitX();     // the joint's local axis most perpendicular to `axis`, orthogonalised
  Vec3 v = Vec3::UnitZ();     // axis × u
};

// Frame of one joint; `joint` must be a valid index of a validated skeleton.
JointFrame joint_frame(const Skeleton& skeleton, int joint);

// All angles in radians. Defaults: unlimited rotation, bone length exactly the rest length.
struct JointLimits {
  bool twist = false;     // limit the twist about the bone axis to [twist_min, twist_max] ⊂ [-π, π]
  float twist_min = 0.0f;
  float twist_max = 0.0f;
  bool swing = false;     // limit the bone direction to an ellipse (in angle space about the rest axis)
  float swing_pos_u = 0.0f, swing_neg_u = 0.0f;  // max swing towards +u / -u, in [0, π]
  float swing_pos_v = 0.0f, swing_neg_v = 0.0f;  // max swing towards +v / -v, in [0, π]
  bool hinge = false;     // one rotation axis only (knees, elbows); replaces swing and twist
  Vec3 hinge_axis = Vec3::UnitX();  // joint's local frame, any length > 0
  float hinge_min = 0.0f;           // angle about hinge_axis from the rest rotation, [-π, π]
  float hinge_max = 0.0f;
  float length_min = 1.0f;  // the joint's offset from its parent may scale to [length_min, length_max]
  float length_max = 1.0f;  // × its rest length (stretch and squash); 0 < min <= max

  bool limits_rotation() const { return twist || swing || hinge; }
  // Checks ranges and finite values; `joint` names the joint in the message.
  Status validate(const std::string& joint) const;
};

// Swing-twist decomposition of a unit quaternion about a unit axis: q = swing * twist, with twist
// a rotation about `axis` and swing a rotation about an axis perpendicular to it.
// Returns the twist angle in [-π, π].
float twist_angle(const Quat& q, const Vec3& axis);

// Projects d (rest-relative local rotation, unit) onto the limits: hinge → the rotation about the
// hinge axis, clamped; otherwise the twist is clamped and then the swung bone direction is moved to
// the closest point of the quadrant's ellipse. Returns d itself when it is inside the limits.
Quat constrain_rotation(const JointLimits& limits, const JointFrame& frame, const Quat& d);

// Closest point to (x, y) on the axis-aligned ellipse with semi-axes rx, ry > 0 (Eberly's robust
// bisection); (x, y) may lie anywhere, the result has the same signs.
void closest_point_on_ellipse(double rx, double ry, double x, double y, double& out_x, double& out_y);

}  // namespace rigless
