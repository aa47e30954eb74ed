#include "toe_bend.h"

#include <algorithm>
#include <cmath>

#include "../core/fk.h"
#include "blend_math.h"

namespace rigless {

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
               const std::vector<uint8_t>& foot_down, const std::vector<uint8_t>& slow, float clearance,
               const Ground& ground, const CaptureFloor& floor, const ToeBendOptions& o, Clip& clip) {
  const int n = clip.frame_count, J = clip.joint_count;
  const FootPoint& toe = leg.points[toe_slot];
  const int ball = sk.parents[toe.joint];
  std::vector<Transform> local(J);
  std::vector<Mat4> model;
  std::vector<Vec3> ball_at(n), tip_at(n), axis(n);
  std::vector<float> need(n, 0.0f), floor_bend(n, 0.0f);  // bend to the toe's contact height, per frame
  std::vector<float> lo(n), hi(n), ground_at(n);            // the bend's window; ground height under the tip
  for (int f = 0; f < n; ++f) {
    std::copy(clip.local.begin() + static_cast<size_t>(f) * J, clip.local.begin() + static_cast<size_t>(f + 1) * J,
              local.begin());
    local_to_model(sk, local, model);
    ball_at[f] = model[ball].block<3, 1>(0, 3);
    tip_at[f] = (model[toe.joint] * toe.offset_local.homogeneous()).head<3>();
    axis[f] = toe_bend_axis(ball_at[f], tip_at[f]);
    const GroundHit h = project_to_ground(ground, tip_at[f], o.project);
    ground_at[f] = h.hit ? h.point.y() : floor.height(tip_at[f]);
    const float target = ground_at[f] + clearance;
    // The bend may undo the input's own toe bend (a tip the capture curls into the floor goes
    // back towards the rest pose's toe) and go `limit` beyond the input or the rest angle.
    Transform rest_ball = local[ball];
    rest_ball.rotation = sk.rest_local[ball].rotation;
    const Mat4 rest_model = model[sk.parents[ball]] * rest_ball.matrix();
    const Vec3 rest_tip = (rest_model * local[toe.joint].matrix() * toe.offset_local.homogeneous()).head<3>();
    const float to_rest = toe_bend_angle(ball_at[f], tip_at[f], rest_tip.y());
    lo[f] = std::min(0.0f, to_rest) - o.limit;
    hi[f] = std::max(0.0f, to_rest) + o.limit;
    const float a = std::clamp(toe_bend_angle(ball_at[f], tip_at[f], target), lo[f], hi[f]);
    if (down[f]) need[f] = a;
    else
      floor_bend[f] =
          foot_down[f]
              ? a
              : std::min(0.0f,
                         a);  // a swinging toe bends down no further; on a planted foot it is raised to its clearance
  }
  // Held: over a run of frames in which the tip is down, or slow in the input (contacts by
  // motion.h's rule) while the foot is planted, the tip stays on one spot, where it first rests
  // on its clearance in the run (or where the run begins): the toe also turns about the vertical
  // onto it, and off contact takes the height that keeps its distance from the ball (not under
  // its clearance). The input's toe moving on a planted foot slid the tip 5-11 mm (CMU 131_01).
  std::vector<uint8_t> held(n);
  for (int f = 0; f < n; ++f) held[f] = down[f] || (slow[f] && foot_down[f]);
  std::vector<float> aim(n, 0.0f);  // turn about the vertical, positive = counterclockwise from above
  for (int s = 0; s < n; ++s) {
    if (!held[s]) continue;
    int e = s;
    while (e + 1 < n && held[e + 1]) ++e;
    int d = s;  // the spot is where the tip first rests on its clearance in the run, if it does
    while (d < e && !down[d]) ++d;
    if (!down[d]) d = s;
    const Vec3 spot = ball_at[d] + Eigen::AngleAxisf(need[d], axis[d]) * (tip_at[d] - ball_at[d]);
    for (int f = s; f <= e; ++f) {
      const Vec3 v = tip_at[f] - ball_at[f], w = spot - ball_at[f];
      const float r = v.norm(), h_now = std::hypot(v.x(), v.z()), h_want = std::hypot(w.x(), w.z());
      if (h_now < 1e-4f || h_want < 1e-4f) continue;
      aim[f] = std::clamp(std::atan2(v.z() * w.x() - v.x() * w.z(), v.x() * w.x() + v.z() * w.z()), -o.limit, o.limit);
      if (down[f]) continue;
      const float rise = h_want < r ? std::sqrt(r * r - h_want * h_want) : 0.0f;
      const float y = std::max(ball_at[f].y() + (v.y() >= 0.0f ? rise : -rise), ground_at[f] + clearance);
      need[f] = std::clamp(toe_bend_angle(ball_at[f], tip_at[f], y), lo[f], hi[f]);
    }
    s = e;
  }
  // Other frames take a fading share of the bend and turn of the held frames either side.
  std::vector<float> bend = need, turn = aim;
  const int B = std::max(1, o.blend);
  for (int f = 0; f < n; ++f) {
    if (held[f]) continue;
    float sum = 0.0f, turn_sum = 0.0f;
    for (int dir : {-1, 1})
      for (int d = 1; d <= B; ++d) {
        const int g = f + dir * d;
        if (g < 0 || g >= n) break;
        if (!held[g]) continue;
        const float share = 1.0f - smoothstep(float(d) / float(B + 1));
        sum += need[g] * share;
        turn_sum += aim[g] * share;
        break;
      }
    bend[f] = sum < 0.0f || foot_down[f] ? std::max(sum, floor_bend[f]) : sum;
    turn[f] = turn_sum;
  }
  float most = 0.0f;
  for (int f = 0; f < n; ++f) {
    if ((std::fabs(bend[f]) < 1e-7f && std::fabs(turn[f]) < 1e-7f) || axis[f] == Vec3::Zero()) continue;
    std::copy(clip.local.begin() + static_cast<size_t>(f) * J, clip.local.begin() + static_cast<size_t>(f + 1) * J,
              local.begin());
    local_to_model(sk, local, model);
    // The ball's model rotation turned by the bend: local = parent^-1 * bend * parent * local.
    const Quat parent = rotation_of(model[sk.parents[ball]]);
    const Quat by(Eigen::AngleAxisf(turn[f], Vec3::UnitY()) * Eigen::AngleAxisf(bend[f], axis[f]));
    Transform& t = clip.at(f, ball);
    t.rotation = (parent.inverse() * by * parent * t.rotation).normalized();
    most = std::max(most, std::fabs(bend[f]));
  }
  return most;
}

}  // namespace rigless
