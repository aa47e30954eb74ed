#include "walk_clip.h"

#include <algorithm>
#include <cmath>

#include "foot_plan.h"

namespace rigless {

namespace {

const float kPi = 3.14159265f;
const float kDeg = kPi / 180.0f;
const float kReach = 0.995f;  // the legs never stretch fully straight (no knee pop)

Quat about(const Vec3& axis, float angle) { return Quat(Eigen::AngleAxisf(angle, axis)); }
Quat yaw_pitch_roll(float yaw, float pitch, float roll) {
  return about(Vec3::UnitY(), yaw) * about(Vec3::UnitX(), pitch) * about(Vec3::UnitZ(), roll);
}

// Rotation taking the orthonormal pair (bone_from, front_from) onto (bone_to, front_to).
Quat frame_rotation(const Vec3& bone_from, const Vec3& front_from, const Vec3& bone_to, const Vec3& front_to) {
  Eigen::Matrix3f from, to;
  from << bone_from, front_from, bone_from.cross(front_from);
  to << bone_to, front_to, bone_to.cross(front_to);
  return Quat(Eigen::Matrix3f(to * from.transpose())).normalized();
}

// Two-bone solve (law of cosines): world rotations of thigh and shin that put the ankle at
// `ankle` with the knee bending towards `pole`. The rest leg is straight along rest_bone, its
// knee bending about the rest frame's X (positive = shin backwards).
struct LegSolve {
  Quat thigh_world;
  float knee_angle = 0.0f;
};
LegSolve solve_leg(const Vec3& hip, const Vec3& ankle, const Vec3& pole, float thigh, float shin,
                   const Vec3& rest_bone) {
  const float max_reach = thigh + shin;
  Vec3 u = ankle - hip;
  const float d = std::clamp(u.norm(), std::abs(thigh - shin) + 1e-4f, max_reach * 0.9999f);
  u.normalize();
  const Vec3 w = (pole - pole.dot(u) * u).normalized();
  const float cos_hip = std::clamp((thigh * thigh + d * d - shin * shin) / (2 * thigh * d), -1.0f, 1.0f);
  const float hip_angle = std::acos(cos_hip);
  const Vec3 knee = hip + thigh * (std::cos(hip_angle) * u + std::sin(hip_angle) * w);
  const Vec3 bone = (knee - hip) / thigh;
  const Vec3 front = (w - w.dot(bone) * bone).normalized();
  const Vec3 shin_dir = (ankle - knee).normalized();
  const Vec3 rest_front = (Vec3::UnitZ() - Vec3::UnitZ().dot(rest_bone) * rest_bone).normalized();
  LegSolve out;
  out.thigh_world = frame_rotation(rest_bone, rest_front, bone, front);
  out.knee_angle = std::atan2(-shin_dir.dot(front), shin_dir.dot(bone));
  return out;
}

struct Leg {
  int hip_joint, up_leg, leg, foot, toe;
  float thigh, shin;
  FootPlan plan;
};

// Pelvis motion: sway towards the stance leg, bob (high at mid-stance), yaw with the swinging
// leg and a small drop of the swing-side hip. phase: left foot's cycle fraction (0 = left strike).
struct Pelvis {
  float sway, bob, yaw, roll;
};
Pelvis pelvis_at(float phase) {
  const float c = 2 * kPi * phase;
  return {0.022f * std::sin(c), 0.022f * std::cos(2 * c - 4 * kPi * 0.27f), -4.0f * kDeg * std::cos(c),
          3.0f * kDeg * std::sin(c)};
}

}  // namespace

Clip walk_clip(const Skeleton& sk, const WalkParams& params) {
  Clip clip;
  clip.name = "walk";
  clip.fps = params.fps;
  const int frames = static_cast<int>(std::lround(params.duration * params.fps)) + 1;
  clip.resize(frames, sk.joint_count());
  auto J = [&](const std::string& name) { return sk.find(name); };
  auto offset = [&](int j) { return sk.rest_local[j].translation; };

  const float stride = params.speed * params.cycle;
  Leg legs[2];
  for (int side = 0; side < 2; ++side) {
    const std::string L = side == 0 ? "Left" : "Right";
    Leg& g = legs[side];
    g = {J(side == 0 ? "LHipJoint" : "RHipJoint"),
         J(L + "UpLeg"),
         J(L + "Leg"),
         J(L + "Foot"),
         J(L + "ToeBase"),
         offset(J(L + "Leg")).norm(),
         offset(J(L + "Foot")).norm(),
         {}};
    g.plan.foot = {offset(J(L + "Heel")), offset(J(L + "ToeBase")), offset(J(L + "Toe_End"))};
    g.plan.x = (side == 0 ? 1.0f : -1.0f) * 0.07f;
    g.plan.cycle = params.cycle;
    g.plan.stride = stride;
    g.plan.first_strike = side == 0 ? 0.1f : 0.1f + 0.5f * params.cycle;
    // The ankle passes under the hip at mid-stance (a quarter cycle after the strike).
    g.plan.first_heel_z = params.speed * (g.plan.first_strike + 0.25f * params.cycle) + g.plan.foot.heel.z();
  }
  const float left_strike = legs[0].plan.first_strike;
  auto phase_at = [&](float t) {
    const float c = (t - left_strike) / params.cycle;
    return c - std::floor(c);
  };
  auto pelvis_rotation = [&](const Pelvis& p) { return yaw_pitch_roll(p.yaw, 0.0f, p.roll); };

  // Pelvis height: the highest that lets both legs reach their ankles on every frame, plus bob.
  float base = sk.rest_local[0].translation.y();
  for (int f = 0; f < frames; ++f) {
    const float t = f / params.fps;
    const Pelvis p = pelvis_at(phase_at(t));
    const Vec3 root(p.sway, 0.0f, params.speed * t);
    for (const Leg& g : legs) {
      const Vec3 hip = root + pelvis_rotation(p) * (offset(g.hip_joint) + offset(g.up_leg));
      const Vec3 ankle = g.plan.at(t).ankle;
      const float reach = kReach * (g.thigh + g.shin);
      const float dxz = Vec3(hip.x() - ankle.x(), 0.0f, hip.z() - ankle.z()).norm();
      base = std::min(base, ankle.y() + std::sqrt(std::max(reach * reach - dxz * dxz, 0.0f)) - hip.y() - p.bob);
    }
  }

  const Vec3 rest_forearm[2] = {offset(J("LeftHand")).normalized(), offset(J("RightHand")).normalized()};
  for (int f = 0; f < frames; ++f) {
    const float t = f / params.fps;
    const float phase = phase_at(t);
    const Pelvis p = pelvis_at(phase);
    for (int j = 0; j < sk.joint_count(); ++j) clip.at(f, j) = sk.rest_local[j];

    Transform& hips = clip.at(f, 0);
    hips.translation = Vec3(p.sway, base + p.bob, params.speed * t);
    hips.rotation = pelvis_rotation(p);

    // Trunk: lean forward a little, counter-rotate the chest against the pelvis, keep the head level.
    clip.at(f, J("LowerBack")).rotation = yaw_pitch_roll(-0.4f * p.yaw, 3.0f * kDeg, -0.5f * p.roll);
    clip.at(f, J("Spine")).rotation = yaw_pitch_roll(-0.5f * p.yaw, 0.0f, -0.3f * p.roll);
    clip.at(f, J("Spine1")).rotation = yaw_pitch_roll(-0.4f * p.yaw, 0.0f, -0.2f * p.roll);
    clip.at(f, J("Neck")).rotation = yaw_pitch_roll(0.15f * p.yaw, -2.0f * kDeg, 0.0f);
    clip.at(f, J("Neck1")).rotation = yaw_pitch_roll(0.15f * p.yaw, -1.0f * kDeg, 0.0f);

    // Arms: down from the A-pose, swinging against the legs (left arm forward at right strike).
    for (int side = 0; side < 2; ++side) {
      const std::string L = side == 0 ? "Left" : "Right";
      const float sign = side == 0 ? 1.0f : -1.0f;
      const float forward =
          0.5f - 0.5f * std::cos(2 * kPi * (phase - (side == 0 ? 0.05f : 0.55f)));  // 0 back, 1 forward
      const float swing = -(-10.0f + 30.0f * forward) * kDeg;  // about X: negative = hand forward
      clip.at(f, J(L + "Arm")).rotation = about(Vec3::UnitX(), swing) * about(Vec3::UnitZ(), -sign * 38.0f * kDeg);
      const Vec3 elbow_axis = rest_forearm[side].cross(Vec3::UnitZ()).normalized();
      clip.at(f, J(L + "ForeArm")).rotation = about(elbow_axis, (12.0f + 18.0f * forward) * kDeg);
    }

    // Legs: place each foot where the plan says, solving hip and knee analytically.
    const Quat pelvis_world = hips.rotation;
    const Vec3 pole = about(Vec3::UnitY(), p.yaw) * Vec3::UnitZ();
    for (const Leg& g : legs) {
      const FootPose foot = g.plan.at(t);
      const Vec3 hip = hips.translation + pelvis_world * (offset(g.hip_joint) + offset(g.up_leg));
      const LegSolve s = solve_leg(hip, foot.ankle, pole, g.thigh, g.shin, offset(g.leg).normalized());
      const Quat shin_world = s.thigh_world * about(Vec3::UnitX(), s.knee_angle);
      clip.at(f, g.up_leg).rotation = (pelvis_world.conjugate() * s.thigh_world).normalized();
      clip.at(f, g.leg).rotation = about(Vec3::UnitX(), s.knee_angle);
      clip.at(f, g.foot).rotation = (shin_world.conjugate() * about(Vec3::UnitX(), foot.pitch)).normalized();
      clip.at(f, g.toe).rotation = about(Vec3::UnitX(), foot.toe_bend);
    }
  }
  return clip;
}

}  // namespace rigless
