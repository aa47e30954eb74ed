#include "detached_leg.h"

#include <algorithm>
#include <cmath>

#include "../core/fk.h"

namespace rigless {
namespace {

Quat model_rotation(const std::vector<Mat4>& model, int j) {
  return Quat(model[j].block<3, 3>(0, 0).colwise().normalized().eval()).normalized();
}

// Gives joint j the model rotation `want` (its parent's as it is now).
void set_model_rotation(const Skeleton& sk, const std::vector<Mat4>& model, int j, const Quat& want,
                        std::vector<Transform>& local) {
  const int p = sk.parents[j];
  const Quat parent = p < 0 ? Quat::Identity() : model_rotation(model, p);
  local[j].rotation = (parent.inverse() * want).normalized();
}

}  // namespace

void place_detached_leg(const Skeleton& sk, const Leg& leg, const Vec3& target, const Quat& rotation,
                        std::vector<Transform>& local, std::vector<Mat4>& model) {
  local_to_model(sk, local, model);
  // The foot: its local translation and rotation under its own parent.
  const int fp = sk.parents[leg.ankle];
  const Mat4 parent = fp < 0 ? Mat4::Identity() : model[fp];
  local[leg.ankle].translation = (parent.inverse() * target.homogeneous()).head<3>();
  set_model_rotation(sk, model, leg.ankle, rotation, local);
  local_to_model(sk, local, model);
  auto pos = [&](int j) { return Vec3(model[j].block<3, 1>(0, 3)); };
  const Vec3 u = pos(leg.upper), k = pos(leg.knee);
  const Vec3 e = (model[leg.knee] * leg.shin_end_local.homogeneous()).head<3>();
  const float a = (k - u).norm(), b = (e - k).norm();
  if (a < 1e-6f || b < 1e-6f) return;
  // Knee: the interior angle that puts the shin's end at the target's distance from the hip.
  const float d = std::clamp((target - u).norm(), std::fabs(a - b) + 1e-4f, a + b - 1e-4f);
  const Vec3 v1 = u - k, v2 = e - k;
  Vec3 n = v1.cross(v2);
  if (n.norm() < 1e-6f * a * b) n = v1.cross(target - u);  // straight leg: bend towards the target
  if (n.norm() < 1e-9f) return;
  n.normalize();
  const float now = std::atan2(v1.cross(v2).dot(n), v1.dot(v2));
  const float want = std::acos(std::clamp((a * a + b * b - d * d) / (2 * a * b), -1.0f, 1.0f));
  set_model_rotation(sk, model, leg.knee, Quat(Eigen::AngleAxisf(want - now, n)) * model_rotation(model, leg.knee), local);
  local_to_model(sk, local, model);
  // Hip: turn the whole leg so the shin's end points at the target.
  const Vec3 e2 = (model[leg.knee] * leg.shin_end_local.homogeneous()).head<3>();
  const Quat turn = Quat::FromTwoVectors(e2 - u, target - u);
  set_model_rotation(sk, model, leg.upper, turn * model_rotation(model, leg.upper), local);
  local_to_model(sk, local, model);
}

}  // namespace rigless
