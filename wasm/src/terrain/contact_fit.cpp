#include "contact_fit.h"

#include <algorithm>
#include <cmath>

#include "blend_math.h"

namespace rigless {

// The bent toe's tip moves on the foot as the input bends the toe (the toe bend holds it on its
// spot), so while two rigid points (heel, ball) hold the foot it gives way to them: its weight
// fades as the weaker of the two settles, and it joins the fit as the point of a rigid foot
// where it touched down (its offset then) as far as a rigid point holds the foot.
void ContactFit::rigid_weights(int f, size_t count, float& w1, float& w2) const {
  w1 = w2 = 0.0f;
  for (size_t i = 0; i < count; ++i) {
    const Lock& l = locks_[i];
    if (l.point == leg_.bent_toe || f < l.first || f > l.last) continue;
    const float w = lock_weight(l, f, blend_);
    if (w > w1) w2 = w1, w1 = w;
    else w2 = std::max(w2, w);
  }
}

// How far the bent toe's tip keeps the heading it touched down with: in as a rigid point settles
// after its touch-down, held while one stays down, out over the blend frames after the last one
// lifts. The input turns the toe sideways on the foot as well as bending it; followed as the
// rigid points fade before their lift, that would turn the foot about the vertical and swing the
// rising heel round the ball.
float ContactFit::toe_hold(int f, size_t count) const {
  float h = 0.0f;
  for (size_t i = 0; i < count; ++i) {
    const Lock& l = locks_[i];
    if (l.point == leg_.bent_toe || f < l.first) continue;
    h = std::max(h, f <= l.last ? smoothstep(float(f - l.first + 1) / float(blend_ + 1))
                                : 1.0f - smoothstep(float(f - l.last) / float(blend_ + 1)));
  }
  return h;
}

ContactFit::ToeState ContactFit::toe_state(int f, size_t count) const {
  ToeState t;
  rigid_weights(f, count, t.w1, t.w2);
  t.hold = toe_hold(f, count);
  // The tip's reach along the ground from the ball's lock is the two locks' distance.
  for (size_t i = 0; i < count; ++i) {
    const Lock& l = locks_[i];
    if (l.point != leg_.bent_toe_ball || f < l.first) continue;
    const float c = f <= l.last ? 1.0f : 1.0f - smoothstep(float(f - l.last) / float(blend_ + 1));
    if (c > t.reach_share) t.reach_share = c, t.ball_lock = &l;
  }
  return t;
}

float ContactFit::fit_weight(const Lock& l, int f, const ToeState& t) const {
  return lock_weight(l, f, blend_) * (l.point == leg_.bent_toe ? 1.0f - std::min(1.0f, t.w2) : 1.0f);
}

// A lock's point in the ankle's frame; the bent toe's tip rises over the ball as the rigid
// points' weight says, and keeps its heading about the vertical while one of them is down.
Vec3 ContactFit::point_offset(const Lock& l, int f, const Quat& q, const ToeState& t) const {
  const std::vector<Vec3>& o = leg_.point_offset[l.point];
  if (l.point != leg_.bent_toe) return o[f];
  const Vec3 ball = leg_.point_offset[leg_.bent_toe_ball][f];
  const Vec3 bent = o[f] + std::min(1.0f, t.w1) * (o[l.first] - o[f]);
  const Vec3 bend = q * (bent - ball);
  const Vec3 heading = q * (o[f] + t.hold * (o[l.first] - o[f]) - ball);
  float h = std::hypot(bend.x(), bend.z());
  const float g = std::hypot(heading.x(), heading.z()), r = bend.norm();
  if (h < 1e-6f || g < 1e-6f) return bent;
  // While the ball is down too, the toe bends so that the tip reaches its lock from the ball's:
  // the input's own toe bend (a toe curled as the heel lifts) would otherwise pull the ball off
  // its lock as the tip's weight grows.
  float y = bend.y();
  if (t.ball_lock) {
    const Vec3 d = l.on(f) - t.ball_lock->on(std::min(f, t.ball_lock->last));
    const float reach = std::hypot(d.x(), d.z());
    if (reach < r) {
      h += t.reach_share * (reach - h);
      y = std::copysign(std::sqrt(std::max(0.0f, r * r - h * h)), bend.y());
    }
  }
  const Vec3 turned(heading.x() * h / g, y, heading.z() * h / g);
  return Vec3(ball + q.inverse() * turned);
}

bool ContactFit::fit(int f, Quat& q, size_t count, Vec3& a, Vec3& centre, HeldTurn* held) const {
  const ToeState t = toe_state(f, count);
  Vec3 sum = Vec3::Zero(), csum = Vec3::Zero();
  float wsum = 0.0f, best = 0.0f;
  for (size_t i = 0; i < count; ++i) {
    const Lock& l = locks_[i];
    if (f < l.first || f > l.last) continue;
    const float w = fit_weight(l, f, t);
    sum += w * (l.on(f) - q * point_offset(l, f, q, t));
    csum += w * l.on(f);
    wsum += w;
    if (w > best) best = w, pivot_[f] = l.point;
  }
  if (wsum <= 0.0f) return false;
  a = sum / wsum;
  centre = csum / wsum;
  turn_about_vertical(f, count, t, centre, wsum, q, a, held);
  return true;
}

// The turn about the vertical that best fits the points onto their locks (2D Procrustes about
// their centres). One point down leaves it free: in the placement pass (held given) the turn the
// locks last asked for fades out over the blend frames; back at the input heading at once, a foot
// turning on the spot on its ball would swing its heel round as the toe lifts, and held on, a
// long turn on the ball would leave the foot far off its input when it lifts.
void ContactFit::turn_about_vertical(int f, size_t count, const ToeState& t, const Vec3& centre, float wsum, Quat& q,
                                     Vec3& a, HeldTurn* held) const {
  Vec3 psum = Vec3::Zero();
  for (size_t i = 0; i < count; ++i) {
    const Lock& l = locks_[i];
    if (f >= l.first && f <= l.last) psum += fit_weight(l, f, t) * (a + q * point_offset(l, f, q, t));
  }
  const Vec3 pc = psum / wsum;
  float dot = 0.0f, cross = 0.0f;
  for (size_t i = 0; i < count; ++i) {
    const Lock& l = locks_[i];
    if (f < l.first || f > l.last) continue;
    const float w = fit_weight(l, f, t);
    const Vec3 u = a + q * point_offset(l, f, q, t) - pc, v = l.on(f) - centre;
    dot += w * (v.x() * u.x() + v.z() * u.z());
    cross += w * (v.x() * u.z() - v.z() * u.x());
  }
  // One point (or points on one spot) leaves the turn undefined: atan2 of rounding noise would
  // spin the foot about the vertical.
  const bool free = std::hypot(dot, cross) < 1e-6f * wsum;
  if (free && !held) return;
  const float fade = held ? 1.0f - smoothstep(float(f - held->frame) / float(blend_ + 1)) : 0.0f;
  const Quat yaw =
      free ? Quat::Identity().slerp(fade, held->turn) : Quat(Eigen::AngleAxisf(std::atan2(cross, dot), Vec3::UnitY()));
  if (held && !free) *held = {yaw, f};
  const Vec3 d = yaw * (a - pc);
  a = Vec3(centre.x() + d.x(), a.y(), centre.z() + d.z());
  q = (yaw * q).normalized();
}

}  // namespace rigless
