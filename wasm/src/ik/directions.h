// Direction helpers shared by the FABRIK tree path and chain fast path (fabrik_tree.cpp, fabrik_chain.cpp).
#pragma once
#include <cmath>

#include "../core/transform.h"

namespace rigless::ik_detail {

inline Vec3 any_perpendicular(const Vec3& v) {
  const Vec3 e = std::abs(v.x()) < 0.9f * v.norm() ? Vec3::UnitX() : Vec3::UnitY();
  return v.cross(e).normalized();
}

// Smallest rotation taking direction `from` to `to` (model space); identity when either is ~0.
// The half-way quaternion (|a||b| + a·b, a × b), normalised: cheaper than Eigen's FromTwoVectors.
inline Quat rotation_between(const Vec3& from, const Vec3& to) {
  const float norms = std::sqrt(from.squaredNorm() * to.squaredNorm());
  if (norms < 1e-12f) return Quat::Identity();
  const float w = norms + from.dot(to);
  if (w < 1e-6f * norms) {  // opposite directions: half a turn about any perpendicular axis
    const Vec3 axis = any_perpendicular(from);
    return Quat(0.0f, axis.x(), axis.y(), axis.z());
  }
  const Vec3 v = from.cross(to);
  return Quat(w, v.x(), v.y(), v.z()).normalized();
}

}  // namespace rigless::ik_detail
