#include "foot_plane.h"

#include <Eigen/Dense>
#include <cmath>

namespace rigless {

Vec3 foot_plane_fit(const std::vector<Vec3>& points, const std::vector<float>& heights,
                    const std::vector<float>& weights, const Vec3& centre, const Vec3& along, const Vec3& side,
                    float roll_to) {
  Eigen::Matrix3f A = Eigen::Matrix3f::Zero();
  Eigen::Vector3f b = Eigen::Vector3f::Zero();
  for (size_t k = 0; k < points.size(); ++k) {
    const Vec3 v = points[k] - centre;
    const Eigen::Vector3f row(v.dot(along), v.dot(side), 1.0f);
    A += weights[k] * row * row.transpose();
    b += weights[k] * row * (heights[k] - points[k].y());
  }
  A(0, 0) += 1e-6f;  // (1 mm / m)^2: one point down leaves the input's pitch
  A(1, 1) += 4e-4f;  // (2 cm)^2: roll only where the down points span the foot's width
  b(1) += 4e-4f * roll_to;
  A(2, 2) += 1e-9f;
  const Eigen::Vector3f x = A.ldlt().solve(b);
  return x.allFinite() ? Vec3(x[0], x[1], x[2]) : Vec3::Zero();
}

void turn_foot(const Vec3& pitch_roll, const Vec3& centre, const Vec3& along, const Vec3& side, Vec3& ankle, Quat& q) {
  const Vec3 axis = side * pitch_roll.x() - along * pitch_roll.y();
  const float angle = axis.norm();
  if (angle < 1e-9f) return;
  // side x along = up and along x side = -up (side = along x up): the small-angle model above.
  const Quat r(Eigen::AngleAxisf(angle, axis / angle));
  ankle = centre + r * (ankle - centre);
  q = (r * q).normalized();
}

}  // namespace rigless
