#include "toe_bend.h"

#include <algorithm>
#include <cmath>

#include "../core/fk.h"

namespace rigless {
namespace {

float smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}


}  // namespace

int bendable_toe(const Skeleton& sk, const Leg& leg) {
  int ball = -1, toe = -1;
  for (int i = 0; i < static_cast<int>(leg.points.size()); ++i) {
    if (leg.points[i].role == FootRole::ball) ball = i;
    if (leg.points[i].role == FootRole::toe) toe = i;
  }
  if (ball < 0 || toe < 0 || leg.points[ball].derived || leg.points[toe].derived) return -1;
  const int b = leg.points[ball].joint, t = leg.points[toe].joint;
  return sk.parents[b] == leg.ankle && sk.parents[t] == b ? toe : -1;
}

Vec3 toe_bend_axis(const Vec3& ball, const Vec3& tip) {
  Vec3 d = tip - ball;
  d.y() = 0.0f;
  if (d.norm() < 1e-6f) return Vec3::Zero();
  return d.normalized().cross(Vec3::UnitY());  // turning the tip's direction about d x up raises it
}

float toe_bend_angle(const Vec3& ball, const Vec3& tip, float target_y) {
  const Vec3 v = tip - ball;
  const float r = v.norm(), h = std::hypot(v.x(), v.z());
  if (r < 1e-6f || h < 1e-6f) return 0.0f;
  const float now = std::atan2(v.y(), h);
  const float want = std::asin(std::clamp((target_y - ball.y()) / r, -1.0f, 1.0f));
  return want - now;
}

float bend_toe(const Skeleton& sk, const Leg& leg, int toe_slot, const std::vector<uint8_t>& down,
               const std::vector<uint8_t>& foot_down, float clearance,
               const Ground& ground, const CaptureFloor& floor, const ToeBendOptions& o, Clip& clip) {
  const int n = clip.frame_count, J = clip.joint_count;
  const FootPoint& toe = leg.points[toe_slot];
  const int ball = sk.parents[toe.joint];
  std::vector<Transform> local(J);
  std::vector<Mat4> model;
  std::vector<Vec3> ball_at(n), tip_at(n), axis(n);
  std::vector<float> need(n, 0.0f), floor_bend(n, 0.0f);  // bend to the toe's contact height, per frame
  for (int f = 0; f < n; ++f) {
    std::copy(clip.local.begin() + static_cast<size_t>(f) * J, clip.local.begin() + static_cast<size_t>(f + 1) * J,
              local.begin());
    local_to_model(sk, local, model);
    ball_at[f] = model[ball].block<3, 1>(0, 3);
    tip_at[f] = (model[toe.joint] * toe.offset_local.homogeneous()).head<3>();
    axis[f] = toe_bend_axis(ball_at[f], tip_at[f]);
    const GroundHit h = project_to_ground(ground, tip_at[f], o.project);
    const float target = (h.hit ? h.point.y() : floor.height(tip_at[f])) + clearance;
    // The bend may undo the input's own toe bend (a tip the capture curls into the floor goes
    // back towards the rest pose's toe) and go `limit` beyond the input or the rest angle.
    Transform rest_ball = local[ball];
    rest_ball.rotation = sk.rest_local[ball].rotation;
    const Mat4 rest_model = model[sk.parents[ball]] * rest_ball.matrix();
    const Vec3 rest_tip = (rest_model * local[toe.joint].matrix() * toe.offset_local.homogeneous()).head<3>();
    const float to_rest = toe_bend_angle(ball_at[f], tip_at[f], rest_tip.y());
    const float a = std::clamp(toe_bend_angle(ball_at[f], tip_at[f], target), std::min(0.0f, to_rest) - o.limit,
                               std::max(0.0f, to_rest) + o.limit);
    if (down[f]) need[f] = a;
    else floor_bend[f] = foot_down[f] ? a : std::min(0.0f, a);  // a swinging toe bends down no further; on a planted foot it is raised to its clearance
  }
  // Up frames take a fading share of the bend of the contacts either side.
  std::vector<float> bend = need;
  const int B = std::max(1, o.blend);
  for (int f = 0; f < n; ++f) {
    if (down[f]) continue;
    float sum = 0.0f;
    for (int dir : {-1, 1})
      for (int d = 1; d <= B; ++d) {
        const int g = f + dir * d;
        if (g < 0 || g >= n) break;
        if (!down[g]) continue;
        sum += need[g] * (1.0f - smoothstep(float(d) / float(B + 1)));
        break;
      }
    bend[f] = sum < 0.0f || foot_down[f] ? std::max(sum, floor_bend[f]) : sum;
  }
  float most = 0.0f;
  for (int f = 0; f < n; ++f) {
    if (std::fabs(bend[f]) < 1e-7f || axis[f] == Vec3::Zero()) continue;
    std::copy(clip.local.begin() + static_cast<size_t>(f) * J, clip.local.begin() + static_cast<size_t>(f + 1) * J,
              local.begin());
    local_to_model(sk, local, model);
    // The ball's model rotation turned by the bend: local = parent^-1 * bend * parent * local.
    const Quat parent = rotation_of(model[sk.parents[ball]]);
    const Quat turn(Eigen::AngleAxisf(bend[f], axis[f]));
    Transform& t = clip.at(f, ball);
    t.rotation = (parent.inverse() * turn * parent * t.rotation).normalized();
    most = std::max(most, std::fabs(bend[f]));
  }
  return most;
}

}  // namespace rigless
