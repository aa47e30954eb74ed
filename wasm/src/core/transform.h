// Translation-rotation-scale transform, the unit of joint poses (glTF's TRS convention:
// M = T * R * S).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rigless {

using Vec3 = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;
using Mat4 = Eigen::Matrix4f;

struct Transform {
  Vec3 translation = Vec3::Zero();
  Quat rotation = Quat::Identity();
  Vec3 scale = Vec3::Ones();

  Mat4 matrix() const {
    Mat4 m = Mat4::Identity();
    m.block<3, 3>(0, 0) = rotation.toRotationMatrix() * scale.asDiagonal();
    m.block<3, 1>(0, 3) = translation;
    return m;
  }
};

// Composes parent * child for TRS transforms, exact when scales are uniform (the usual case
// for skeletons); non-uniform scale with rotation is handled by FK through matrices.
inline Transform compose(const Transform& parent, const Transform& child) {
  Transform out;
  out.rotation = (parent.rotation * child.rotation).normalized();
  out.scale = parent.scale.cwiseProduct(child.scale);
  out.translation = parent.translation + parent.rotation * parent.scale.cwiseProduct(child.translation);
  return out;
}

}  // namespace rigless
