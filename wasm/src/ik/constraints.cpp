#include "constraints.h"

#include <algorithm>
#include <cmath>

namespace rigless {

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr double kMinRadius = 1e-6;  // a zero swing angle becomes a needle-thin ellipse

bool finite(float x) { return std::isfinite(x); }

Vec3 most_perpendicular_axis(const Vec3& a) {
  const Vec3 m = a.cwiseAbs();
  if (m.x() <= m.y() && m.x() <= m.z()) return Vec3::UnitX();
  return m.y() <= m.z() ? Vec3::UnitY() : Vec3::UnitZ();
}

// Eberly's GetRoot: root s of (r0 z0 / (s + r0))² + (z1 / (s + 1))² = 1 for a point outside.
double ellipse_root(double r0, double z0, double z1, double g) {
  const double n0 = r0 * z0;
  double s0 = z1 - 1.0;
  double s1 = g < 0 ? 0.0 : std::sqrt(n0 * n0 + z1 * z1) - 1.0;
  double s = 0.0;
  for (int i = 0; i < 64; ++i) {
    s = 0.5 * (s0 + s1);
    if (s == s0 || s == s1) break;
    const double a = n0 / (s + r0), b = z1 / (s + 1.0);
    const double gs = a * a + b * b - 1.0;
    if (gs > 0) s0 = s;
    else if (gs < 0) s1 = s;
    else break;
  }
  return s;
}

// First quadrant, e0 >= e1 > 0, y0, y1 >= 0.
void closest_first_quadrant(double e0, double e1, double y0, double y1, double& x0, double& x1) {
  if (y1 > 0) {
    if (y0 > 0) {
      const double z0 = y0 / e0, z1 = y1 / e1, g = z0 * z0 + z1 * z1 - 1.0;
      if (g != 0) {
        const double r0 = (e0 / e1) * (e0 / e1);
        const double s = ellipse_root(r0, z0, z1, g);
        x0 = r0 * y0 / (s + r0);
        x1 = y1 / (s + 1.0);
      } else {
        x0 = y0;
        x1 = y1;
      }
    } else {
      x0 = 0;
      x1 = e1;
    }
  } else {
    const double numer0 = e0 * y0, denom0 = e0 * e0 - e1 * e1;
    if (numer0 < denom0) {
      const double xde0 = numer0 / denom0;
      x0 = e0 * xde0;
      x1 = e1 * std::sqrt(std::max(0.0, 1.0 - xde0 * xde0));
    } else {
      x0 = e0;
      x1 = 0;
    }
  }
}

Quat clamp_twist_swing(const JointLimits& limits, const JointFrame& frame, const Quat& d) {
  const Vec3& a = frame.axis;
  // Twist part about the bone axis, clamped.
  const float twist = twist_angle(d, a);
  const Quat twist_q(Eigen::AngleAxisf(twist, a));
  const Quat swing_q = (d * twist_q.conjugate()).normalized();
  const float twist_c = limits.twist ? std::clamp(twist, limits.twist_min, limits.twist_max) : twist;
  const Quat twist_out = twist_c == twist ? twist_q : Quat(Eigen::AngleAxisf(twist_c, a));
  if (!limits.swing) return twist_c == twist ? d : (swing_q * twist_out).normalized();

  // Swing as a point in angle space: angle φ from the axis towards direction (x, y) in (u, v).
  const Vec3 s = swing_q * a;
  const double x = s.dot(frame.u), y = s.dot(frame.v);
  const double r = std::hypot(x, y);
  const double phi = std::atan2(r, static_cast<double>(s.dot(a)));
  const double px = r > 1e-12 ? phi * x / r : phi, py = r > 1e-12 ? phi * y / r : 0.0;
  const double rx = std::max(kMinRadius, static_cast<double>(px >= 0 ? limits.swing_pos_u : limits.swing_neg_u));
  const double ry = std::max(kMinRadius, static_cast<double>(py >= 0 ? limits.swing_pos_v : limits.swing_neg_v));
  if ((px / rx) * (px / rx) + (py / ry) * (py / ry) <= 1.0)
    return twist_c == twist ? d : (swing_q * twist_out).normalized();

  double cx, cy;
  closest_point_on_ellipse(rx, ry, px, py, cx, cy);
  const double phi_c = std::hypot(cx, cy);
  Vec3 s_c = a;
  if (phi_c > 1e-12) {
    const Vec3 dir = (static_cast<float>(cx / phi_c) * frame.u + static_cast<float>(cy / phi_c) * frame.v);
    s_c = static_cast<float>(std::cos(phi_c)) * a + static_cast<float>(std::sin(phi_c)) * dir;
  }
  return (Quat::FromTwoVectors(a, s_c) * twist_out).normalized();
}

}  // namespace

JointFrame joint_frame(const Skeleton& skeleton, int joint) {
  JointFrame f;
  Vec3 sum = Vec3::Zero();
  for (int c : skeleton.children(joint)) {
    const Vec3& t = skeleton.rest_local[c].translation;
    if (t.norm() > 1e-8f) sum += t.normalized();
  }
  if (sum.norm() < 1e-6f) {  // leaf, or children cancel out: the incoming bone in this joint's frame
    const Transform& r = skeleton.rest_local[joint];
    sum = r.rotation.conjugate() * r.translation;
  }
  if (sum.norm() > 1e-8f) f.axis = sum.normalized();
  const Vec3 e = most_perpendicular_axis(f.axis);
  f.u = (e - e.dot(f.axis) * f.axis).normalized();
  f.v = f.axis.cross(f.u);
  return f;
}

Status JointLimits::validate(const std::string& joint) const {
  // The message's prefix is made only on failure: the leg solve validates every frame.
  const auto who = [&joint] { return "joint '" + joint + "': "; };
  for (float x : {twist_min, twist_max, swing_pos_u, swing_neg_u, swing_pos_v, swing_neg_v, hinge_min, hinge_max,
                  length_min, length_max})
    if (!finite(x)) return Status::error(who() + "a limit is not a finite number");
  if (!hinge_axis.allFinite()) return Status::error(who() + "hinge axis is not finite");
  if (twist && (twist_min > twist_max || twist_min < -kPi - 1e-4f || twist_max > kPi + 1e-4f))
    return Status::error(who() + "twist min " + std::to_string(twist_min) + " > max " + std::to_string(twist_max) +
                         " or outside [-pi, pi]");
  if (swing) {
    for (float x : {swing_pos_u, swing_neg_u, swing_pos_v, swing_neg_v})
      if (x < 0 || x > kPi + 1e-4f) return Status::error(who() + "swing angles must lie in [0, pi]");
  }
  if (hinge) {
    if (hinge_axis.norm() < 1e-6f) return Status::error(who() + "hinge axis has zero length");
    if (hinge_min > hinge_max || hinge_min < -kPi - 1e-4f || hinge_max > kPi + 1e-4f)
      return Status::error(who() + "hinge min " + std::to_string(hinge_min) + " > max " + std::to_string(hinge_max) +
                           " or outside [-pi, pi]");
  }
  if (length_min <= 0 || length_min > length_max)
    return Status::error(who() + "bone length scale needs 0 < min <= max (got " + std::to_string(length_min) + ", " +
                         std::to_string(length_max) + ")");
  return Status::success();
}

float twist_angle(const Quat& q, const Vec3& axis) {
  const float p = q.vec().dot(axis);
  if (std::abs(p) < 1e-9f && std::abs(q.w()) < 1e-9f) return 0.0f;  // a half-turn swing: no twist
  float angle = 2.0f * std::atan2(p, q.w());
  if (angle > kPi) angle -= 2.0f * kPi;
  if (angle < -kPi) angle += 2.0f * kPi;
  return angle;
}

Quat constrain_rotation(const JointLimits& limits, const JointFrame& frame, const Quat& d) {
  if (limits.hinge) {
    const Vec3 h = limits.hinge_axis.normalized();
    const float angle = std::clamp(twist_angle(d, h), limits.hinge_min, limits.hinge_max);
    return Quat(Eigen::AngleAxisf(angle, h));
  }
  if (!limits.twist && !limits.swing) return d;
  return clamp_twist_swing(limits, frame, d);
}

void closest_point_on_ellipse(double rx, double ry, double x, double y, double& out_x, double& out_y) {
  const double ax = std::abs(x), ay = std::abs(y);
  double cx, cy;
  if (rx >= ry) {
    closest_first_quadrant(rx, ry, ax, ay, cx, cy);
  } else {
    closest_first_quadrant(ry, rx, ay, ax, cy, cx);
  }
  out_x = std::copysign(cx, x);
  out_y = std::copysign(cy, y);
}

}  // namespace rigless
