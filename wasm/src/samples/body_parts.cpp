#include "body_parts.h"

#include <algorithm>
#include <cmath>

#include "../core/fk.h"

namespace rigless {

namespace {

// Inigo Quilez's exact round cone (a capsule whose radius varies linearly from a to b).
float round_cone(const Vec3& p, const Vec3& a, const Vec3& b, float r1, float r2) {
  const Vec3 ba = b - a, pa = p - a;
  const float l2 = ba.squaredNorm(), rr = r1 - r2, a2 = l2 - rr * rr, il2 = 1.0f / l2;
  const float y = pa.dot(ba), z = y - l2;
  const float x2 = (pa * l2 - ba * y).squaredNorm(), y2 = y * y * l2, z2 = z * z * l2;
  const float k = (rr > 0 ? 1.0f : rr < 0 ? -1.0f : 0.0f) * rr * rr * x2;
  if ((z > 0 ? 1.0f : -1.0f) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - r2;
  if ((y > 0 ? 1.0f : -1.0f) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - r1;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - r1;
}

float smooth_min(float a, float b, float k) {
  const float h = std::max(k - std::abs(a - b), 0.0f) / k;
  return std::min(a, b) - h * h * k * 0.25f;
}

}  // namespace

float BodyPart::distance(const Vec3& p) const {
  if (kind == Kind::kRoundCone) return round_cone(p, a, b, ra, rb);
  const Vec3 q = axes * (p - center);
  if (kind == Kind::kEllipsoid) {
    const float k0 = q.cwiseQuotient(radii).norm();
    const float k1 = q.cwiseQuotient(radii.cwiseProduct(radii)).norm();
    return k1 > 0.0f ? k0 * (k0 - 1.0f) / k1 : -radii.minCoeff();
  }
  const Vec3 d = q.cwiseAbs() - (radii - Vec3::Constant(rounding));
  return d.cwiseMax(0.0f).norm() + std::min(d.maxCoeff(), 0.0f) - rounding;
}

void BodyPart::bounds(Vec3& lo, Vec3& hi) const {
  if (kind == Kind::kRoundCone) {
    const float r = std::max(ra, rb);
    lo = a.cwiseMin(b) - Vec3::Constant(r);
    hi = a.cwiseMax(b) + Vec3::Constant(r);
    return;
  }
  const Vec3 extent = axes.transpose().cwiseAbs() * radii;  // box of the rotated shape
  lo = center - extent;
  hi = center + extent;
}

float body_field(const std::vector<BodyPart>& parts, const Vec3& p, float blend) {
  float d = 1e9f;
  for (const BodyPart& part : parts) {
    // A part farther than the blend radius beyond the current minimum cannot change it.
    if ((p - part.bound_center).norm() - part.bound_radius > d + blend) continue;
    d = smooth_min(d, part.distance(p), blend);
  }
  return d;
}

std::vector<BodyPart> mannequin_body(const Skeleton& skeleton) {
  std::vector<Mat4> rest_model;
  local_to_model(skeleton, skeleton.rest_local, rest_model);
  auto at = [&](const std::string& name) -> Vec3 { return rest_model[skeleton.find(name)].block<3, 1>(0, 3); };
  auto joint = [&](const std::string& name) { return skeleton.find(name); };
  std::vector<BodyPart> parts;
  auto cone = [&](const std::string& owner, const Vec3& a, float ra, const Vec3& b, float rb) {
    BodyPart p;
    p.kind = BodyPart::Kind::kRoundCone;
    p.joint = joint(owner);
    p.a = a, p.b = b, p.ra = ra, p.rb = rb;
    parts.push_back(p);
  };
  auto shape = [&](BodyPart::Kind kind, const std::string& owner, const Vec3& c, const Vec3& radii,
                   const Eigen::Matrix3f& axes = Eigen::Matrix3f::Identity(), float rounding = 0.0f) {
    BodyPart p;
    p.kind = kind;
    p.joint = joint(owner);
    p.center = c, p.radii = radii, p.axes = axes, p.rounding = rounding;
    parts.push_back(p);
  };
  const auto E = BodyPart::Kind::kEllipsoid;
  const auto B = BodyPart::Kind::kRoundBox;

  // Head, face, neck.
  const Vec3 head = at("Head"), head_top = at("Head_End");
  shape(E, "Head", Vec3(0.0f, 0.5f * (head.y() + head_top.y()) - 0.005f, head.z() + 0.015f),
        Vec3(0.078f, 0.1f, 0.097f));
  shape(E, "Head", Vec3(0.0f, head.y() + 0.01f, head.z() + 0.045f), Vec3(0.055f, 0.045f, 0.06f));  // jaw
  shape(E, "Head", Vec3(0.0f, head.y() + 0.06f, head.z() + 0.11f), Vec3(0.013f, 0.022f, 0.02f));   // nose
  cone("Neck", at("Neck") - Vec3(0.0f, 0.03f, 0.0f), 0.06f, at("Neck1"), 0.052f);
  cone("Neck1", at("Neck1"), 0.052f, head + Vec3(0.0f, 0.02f, 0.0f), 0.05f);

  // Torso: chest, belly, lower back, pelvis, buttocks.
  const Vec3 chest = at("Spine1"), spine = at("Spine"), lower = at("LowerBack"), hips = at("Hips");
  shape(E, "Spine1", chest + Vec3(0.0f, 0.02f, 0.0f), Vec3(0.155f, 0.15f, 0.1f));
  shape(E, "Spine1", chest + Vec3(0.0f, 0.08f, -0.02f), Vec3(0.17f, 0.07f, 0.085f));  // upper back and collar
  shape(E, "Spine", spine + Vec3(0.0f, 0.0f, 0.005f), Vec3(0.135f, 0.12f, 0.095f));
  shape(E, "LowerBack", lower + Vec3(0.0f, -0.01f, 0.005f), Vec3(0.14f, 0.08f, 0.095f));
  shape(E, "Hips", hips + Vec3(0.0f, -0.05f, -0.01f), Vec3(0.16f, 0.1f, 0.105f));
  for (int side : {-1, 1}) shape(E, "Hips", hips + Vec3(0.07f * side, -0.09f, -0.055f), Vec3(0.08f, 0.085f, 0.07f));

  for (int side : {-1, 1}) {
    const std::string L = side > 0 ? "Left" : "Right";
    const float x = static_cast<float>(side);
    // Arm: shoulder, upper arm, forearm, palm, fingers, thumb.
    const Vec3 arm = at(L + "Arm"), fore = at(L + "ForeArm"), hand = at(L + "Hand");
    const Vec3 knuckles = at(L + "FingerBase"), tip = at(L + "HandIndex1");
    const Vec3 along = (knuckles - hand).normalized();
    const Vec3 width(0.0f, 0.0f, 1.0f), thick = along.cross(width);
    Eigen::Matrix3f hand_axes;
    hand_axes.row(0) = along;
    hand_axes.row(1) = thick;
    hand_axes.row(2) = width;
    cone(L + "Shoulder", chest + Vec3(0.05f * x, 0.11f, -0.02f), 0.055f, arm, 0.05f);
    cone(L + "Arm", arm, 0.048f, fore, 0.036f);
    cone(L + "ForeArm", fore, 0.036f, hand, 0.025f);
    shape(E, L + "Hand", 0.45f * (hand + knuckles) + 0.1f * hand, Vec3(0.06f, 0.02f, 0.042f), hand_axes);
    shape(E, L + "FingerBase", 0.5f * (knuckles + tip) + 0.01f * along, Vec3(0.055f, 0.016f, 0.037f), hand_axes);
    cone(L + "Hand", hand + 0.02f * along, 0.014f, at(side > 0 ? "LThumb" : "RThumb"), 0.01f);

    // Leg: thigh, shin and calf, ankle, foot, toes.
    const Vec3 hip = at(L + "UpLeg"), knee = at(L + "Leg"), ankle = at(L + "Foot");
    const Vec3 ball = at(L + "ToeBase"), toe = at(L + "Toe_End"), heel = at(L + "Heel");
    cone(L + "UpLeg", hip, 0.07f, knee, 0.05f);
    shape(E, L + "UpLeg", hip + 0.4f * (knee - hip) + Vec3(0.008f * x, 0.0f, 0.008f), Vec3(0.068f, 0.17f, 0.07f));
    cone(L + "Leg", knee, 0.048f, ankle, 0.032f);
    shape(E, L + "Leg", knee + Vec3(0.0f, -0.14f, -0.02f), Vec3(0.048f, 0.11f, 0.05f));
    cone(L + "Foot", ankle, 0.036f, heel + Vec3(0.0f, 0.035f, 0.015f), 0.032f);
    const float back = heel.z() - 0.018f, front = ball.z() + 0.01f;
    shape(B, L + "Foot", Vec3(ankle.x(), 0.035f, 0.5f * (back + front)), Vec3(0.042f, 0.035f, 0.5f * (front - back)),
          Eigen::Matrix3f::Identity(), 0.026f);
    shape(B, L + "ToeBase", Vec3(ball.x(), 0.017f, 0.5f * (ball.z() + toe.z()) + 0.003f),
          Vec3(0.041f, 0.017f, 0.5f * (toe.z() - ball.z()) + 0.01f), Eigen::Matrix3f::Identity(), 0.016f);
  }
  for (BodyPart& part : parts) {
    Vec3 lo, hi;
    part.bounds(lo, hi);
    part.bound_center = 0.5f * (lo + hi);
    part.bound_radius = 0.5f * (hi - lo).norm();
  }
  return parts;
}

}  // namespace rigless
