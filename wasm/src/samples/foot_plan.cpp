#include "foot_plan.h"

#include <cmath>

namespace rigless {

namespace {

// Phases of the gait cycle, as fractions of it, from heel strike (0).
const float kFootFlat = 0.10f;  // heel-pivot loading ends, the foot is flat
const float kHeelOff = 0.40f;   // the heel rises, pivoting about the ball
const float kToePivot = 0.56f;  // the ball rises, pivoting about the toe tip
const float kToeOff = 0.62f;    // the toe leaves the ground: swing until the next strike
const float kDeg = 3.14159265f / 180.0f;
const float kStrikePitch = -18.0f * kDeg;  // toes up at heel strike
const float kRollPitch = 35.0f * kDeg;     // pitch when the ball starts to rise
// Velocity jumps at the ground events: the heel hits with some speed and the toe leaves quickly,
// as in real gait (a soft, zero-speed touch would hover near the ground).
const Vec3 kImpactVelocity(0.0f, -0.45f, 0.2f);
const Vec3 kLiftVelocity(0.0f, 0.35f, 0.45f);

Quat pitch_rotation(float angle) { return Quat(Eigen::AngleAxisf(angle, Vec3::UnitX())); }

// Stance pose at cycle fraction phase in [0, kToeOff] of the plant whose heel strikes at heel_plant.
FootPose stance(const FootGeometry& foot, const Vec3& heel_plant, float phase) {
  FootPose pose;
  const Vec3 ball_plant = heel_plant - foot.heel + foot.ball;  // the flat foot's ball on the ground
  if (phase < kFootFlat) {  // rotate down about the heel
    const float s = 1.0f - phase / kFootFlat;
    pose.pitch = kStrikePitch * s * s;
    pose.ankle = heel_plant - pitch_rotation(pose.pitch) * foot.heel;
  } else if (phase < kHeelOff) {
    pose.ankle = heel_plant - foot.heel;
  } else if (phase < kToePivot) {  // heel rises about the ball; the toes stay flat
    const float s = (phase - kHeelOff) / (kToePivot - kHeelOff);
    pose.pitch = kRollPitch * s * s;
    pose.toe_bend = -pose.pitch;
    pose.ankle = ball_plant - pitch_rotation(pose.pitch) * foot.ball;
  } else {  // the whole foot rotates about the toe tip, keeping the heel-rise angular speed
    const float rate = 2.0f * kRollPitch / (kToePivot - kHeelOff);
    const float toe_pitch = rate * (phase - kToePivot);
    const Vec3 toe_plant = ball_plant + foot.toe;
    const Vec3 ball = toe_plant - pitch_rotation(toe_pitch) * foot.toe;
    pose.pitch = kRollPitch + toe_pitch;
    pose.toe_bend = -kRollPitch;
    pose.ankle = ball - pitch_rotation(pose.pitch) * foot.ball;
  }
  return pose;
}

// Cubic Hermite on s in [0, 1] with end values and end derivatives (per unit s).
template <typename T>
T hermite(const T& p0, const T& d0, const T& p1, const T& d1, float s) {
  const float s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * d0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * d1;
}

}  // namespace

FootPose FootPlan::at(float time) const {
  const float cycles = (time - first_strike) / cycle;
  const float k = std::floor(cycles);
  const float phase = cycles - k;
  const Vec3 plant(x, 0.0f, first_heel_z + k * stride);
  if (phase <= kToeOff) return stance(foot, plant, phase);

  // Swing from this plant's toe-off to the next plant's heel strike, matching the stance
  // velocities (plus the lift and impact jumps) so the ankle path is smooth in between.
  const float swing = (1.0f - kToeOff) * cycle;  // seconds
  const float eps = 1e-3f;                       // cycle fraction for finite differences
  const Vec3 next = plant + Vec3(0.0f, 0.0f, stride);
  const FootPose a = stance(foot, plant, kToeOff), a_before = stance(foot, plant, kToeOff - eps);
  const FootPose b = stance(foot, next, 0.0f), b_after = stance(foot, next, eps);
  const float to_swing = swing / (eps * cycle);  // d/d(cycle fraction) -> d/ds over the swing
  const Vec3 va = (a.ankle - a_before.ankle) * to_swing + kLiftVelocity * swing;
  const Vec3 vb = (b_after.ankle - b.ankle) * to_swing + kImpactVelocity * swing;
  const float s = (phase - kToeOff) / (1.0f - kToeOff);
  FootPose pose;
  pose.ankle = hermite<Vec3>(a.ankle, va, b.ankle, vb, s);
  pose.ankle.y() += clearance * 16.0f * s * s * (1 - s) * (1 - s);
  pose.pitch =
      hermite<float>(a.pitch, (a.pitch - a_before.pitch) * to_swing, b.pitch, (b_after.pitch - b.pitch) * to_swing, s);
  const float relax = std::min(1.0f, s / 0.6f);  // the toes straighten in the first part of swing
  pose.toe_bend = a.toe_bend * (1.0f - relax * relax * (3.0f - 2.0f * relax));
  return pose;
}

}  // namespace rigless
