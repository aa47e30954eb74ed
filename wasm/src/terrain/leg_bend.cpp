#include "leg_bend.h"

#include <algorithm>
#include <cmath>

#include "../core/fk.h"

namespace rigless {
void bend_knee_to(const Skeleton& sk, const Leg& leg, const Vec3& end_knee, const Vec3& target,
                  std::vector<Transform>& local, std::vector<Mat4>& model) {
  local_to_model(sk, local, model);
  auto pos = [&](int j) { return Vec3(model[j].block<3, 1>(0, 3)); };
  const Vec3 u = pos(leg.upper), k = pos(leg.knee);
  const Vec3 e = (model[leg.knee] * end_knee.homogeneous()).head<3>();
  const float a = (k - u).norm(), b = (e - k).norm();
  if (a < 1e-6f || b < 1e-6f) return;
  const float d = std::clamp((target - u).norm(), std::fabs(a - b) + 1e-4f, a + b - 1e-4f);
  const Vec3 v1 = u - k, v2 = e - k;
  Vec3 n = v1.cross(v2);
  if (n.norm() < 1e-6f * a * b) n = v1.cross(target - u);  // straight leg: bend towards the target
  if (n.norm() < 1e-9f) return;
  n.normalize();
  // Interior knee angle now and the one whose law of cosines gives distance d.
  const float now = std::atan2(v1.cross(v2).dot(n), v1.dot(v2));
  const float want = std::acos(std::clamp((a * a + b * b - d * d) / (2 * a * b), -1.0f, 1.0f));
  set_model_rotation(sk, model, leg.knee, Quat(Eigen::AngleAxisf(want - now, n)) * rotation_of(model[leg.knee]), local);
  local_to_model(sk, local, model);
}

void reach_two_bone(const Skeleton& sk, const Leg& leg, const Vec3& end_knee, const Vec3& target,
                    std::vector<Transform>& local, std::vector<Mat4>& model) {
  bend_knee_to(sk, leg, end_knee, target, local, model);
  const Vec3 u = model[leg.upper].block<3, 1>(0, 3);
  const Vec3 e = (model[leg.knee] * end_knee.homogeneous()).head<3>();
  const Quat turn = Quat::FromTwoVectors(e - u, target - u);
  set_model_rotation(sk, model, leg.upper, turn * rotation_of(model[leg.upper]), local);
  local_to_model(sk, local, model);
}

}  // namespace rigless
