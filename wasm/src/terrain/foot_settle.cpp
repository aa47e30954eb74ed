#include "foot_settle.h"

#include <algorithm>
#include <cmath>

#include "blend_math.h"
#include "foot_plane.h"

namespace rigless {

Vec3 FootSettle::point_at(const Lock& l, int f, const Vec3& a, const Quat& q) const {
  return a + q * leg_.point_offset[l.point][f];
}

bool FootSettle::toe_out(const Lock& l) const { return l.point == leg_.bent_toe && toe_share_ <= 1e-4f; }

bool FootSettle::in_fit(const Lock& l, int f) const { return f >= l.first && f <= l.last && !toe_out(l); }

// The rigid fit along the ground again, the height kept: on a slope a turn about the centre
// moves the points along the ground too (by the turn times their height over the centre),
// which would slide the locked points.
void FootSettle::refit(int f, Vec3& a, Quat& q, Vec3& c) const {
  const float y = a.y();
  fit_.fit(f, q, locks_.size(), a, c);
  a.y() = y;
}

// The bent toe leaves the fit as two other locks (heel and ball) settle after their touch down
// (weight 1 - the least of their weights; settled from the start when down on the first analysed
// frame, a clip that starts standing), as they then fix the pitch alone. While only one of them
// is down (the heel lifted, or the ball came down first) the toe stays out: the foot keeps its
// pitch and the toe bend rests the tip. A tip that the input bends below its clearance would
// otherwise tilt the whole foot onto it, heel down and ball up; a heel touching down again
// meanwhile does not bring it back.
void FootSettle::update_toe_share(int f) {
  others_ = 0;
  float settled = 1.0f;
  for (const Lock& l : locks_)
    if (l.point != leg_.bent_toe && f >= l.first && f <= l.last)
      ++others_, settled = std::min(settled,
                                    l.first <= first_ ? 1.0f : smoothstep(float(f - l.first + 1) / float(blend_ + 1)));
  release_ = leg_.bent_toe >= 0 && others_ == 1;
  toe_share_ = others_ == 0 ? 1.0f : release_ ? 0.0f : std::min(toe_share_, 1.0f - settled);
}

// The down points with their lock heights, and the points about to touch down: one joins the fit
// over the blend frames with a target fading from where the foot would hold it to its lock, so
// the foot tilts onto it without a jump.
FootSettle::FitPoints FootSettle::gather(int f, const Vec3& a, const Quat& q) const {
  FitPoints fp;
  for (const Lock& l : locks_) {
    if (toe_out(l)) continue;
    if (f >= l.first && f <= l.last) {
      fp.points.push_back(point_at(l, f, a, q));
      fp.heights.push_back(l.on(f).y());
      fp.weights.push_back(l.point == leg_.bent_toe ? toe_share_ : 1.0f);
    } else if (f < l.first && f >= l.first - blend_) {
      fp.ramps.push_back({&l, smoothstep(float(f - (l.first - blend_ - 1)) / float(blend_ + 1))});
    }
  }
  return fp;
}

// While two rigid points (heel and ball) hold the foot, it keeps the roll it had when the second
// came down: the roll is damped towards that instead of the input's. The ball sits off the
// heel-toe line, so the input rolling the planted foot would move the ball sideways against the
// heel, and the fit would turn the foot about the vertical as the heel's lock faded.
float FootSettle::roll_back(const Quat& q) const {
  if (side_ref_ == Vec3::Zero()) return 0.0f;
  return -std::asin(std::clamp(Vec3(q * side_ref_).y(), -1.0f, 1.0f));
}

// How far a point about to touch down must go beyond where the input puts it. Where it and the
// point down now both stand on the capture floor: its lock height less the height the input
// gives it at its touch-down over the point down (on that point's lock). The input brings its
// own foot down flat on its floor, so on the clip's own floor this is about zero and the foot
// comes down as the input's does. Elsewhere (a step, a slope, a bump, or no point down): all
// the way to its lock from where the foot would hold it.
float FootSettle::ramp_correction(const Lock& l, const Lock* down, float free, int f, const Quat& q_free) const {
  auto on_floor = [&](const Lock& k, const Vec3& p) {
    return std::fabs(p.y() - leg_.clearance[k.point] - floor_.height(p)) < 1e-3f;
  };
  if (!down || !on_floor(l, l.at) || !on_floor(*down, down->on(std::min(l.first, down->last)))) return l.at.y() - free;
  const int t = l.first;
  const Vec3 spot = down->on(std::min(t, down->last));
  // The input foot at the touch-down turned as the contact turns it now (the ground's slope).
  const Quat turn = q_free * leg_.ankle_rotation[f].inverse();
  const Vec3 rise =
      (turn * leg_.ankle_rotation[t]) * (leg_.point_offset[l.point][t] - leg_.point_offset[down->point][t]);
  return l.at.y() - (spot.y() + rise.y());
}

// Two passes of the plane fit, each followed by the rigid fit along the ground; returns the
// (pitch, roll) applied.
Vec3 FootSettle::tilt_onto_plane(int f, Vec3& a, Quat& q, Vec3& c, const Vec3& along, const Vec3& side, FitPoints& fp) {
  Vec3 total = Vec3::Zero();
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Vec3> all = fp.points;
    std::vector<float> target = fp.heights, w_all = fp.weights;
    if (fp.points.size() == 1 && !fp.ramps.empty()) {  // where the down point alone would put the others
      Vec3 a1 = a;
      Quat q1 = q;
      const Vec3 x = foot_plane_fit(fp.points, fp.heights, fp.weights, c, along, side, roll_back(q));
      turn_foot(x, c, along, side, a1, q1);
      a1.y() += x.z();
      const Lock* down = nullptr;
      for (const Lock& l : locks_)
        if (in_fit(l, f)) down = &l;
      for (const auto& [l, w] : fp.ramps) {
        const float free = point_at(*l, f, a1, q1).y();
        all.push_back(point_at(*l, f, a, q));
        target.push_back(free + w * ramp_correction(*l, down, free, f, q1));
        w_all.push_back(1.0f);
      }
    }
    const Vec3 x = foot_plane_fit(all, target, w_all, c, along, side, roll_back(q));
    turn_foot(x, c, along, side, a, q);
    a.y() += x.z();
    refit(f, a, q, c);
    total += Vec3(x.x(), x.y(), 0.0f);
    size_t i = 0;
    for (const Lock& l : locks_)
      if (in_fit(l, f)) fp.points[i++] = point_at(l, f, a, q);
  }
  return total;
}

// The bent toe's tip back in the fit alone after a release (the ball lifted last) would put the
// input's bent toe on its height at once: the foot would drop and turn up about the tip. The
// height moves there over the blend frames from where the lifted point's lock held it.
void FootSettle::hand_back_to_tip(int f, Vec3& a, const Quat& q) {
  if (release_) last_alone_ = nullptr;
  for (const Lock& l : locks_)
    if (release_ && in_fit(l, f)) last_alone_ = &l;
  if (others_ == 0 && last_alone_ && f > last_alone_->last && f <= last_alone_->last + blend_) {
    const float held_y = a.y() + last_alone_->on(last_alone_->last).y() - point_at(*last_alone_, f, a, q).y();
    a.y() += (1.0f - smoothstep(float(f - last_alone_->last) / float(blend_ + 1))) * (held_y - a.y());
  }
}

// A point touching down is locked where the tilted foot puts it, not where the untilted fit did,
// so the foot does not slide onto the lock as its weight grows. While two rigid points hold the
// foot, the bent toe's lock follows the tip of the rigid foot (its touch-down offset): as the
// foot settles its pitch moves that tip a few mm, and a lock left where the tip first touched
// would turn the foot as the heel's weight fades.
void FootSettle::relock(int f, const Vec3& a, const Quat& q, const Vec3& side) {
  if (others_ >= 2 && side_ref_ == Vec3::Zero()) side_ref_ = q.inverse() * side;
  float w1, w2;
  fit_.rigid_weights(f, locks_.size(), w1, w2);
  for (Lock& l : locks_)
    if (l.first == f || (l.point == leg_.bent_toe && f > l.first && f <= l.last && w2 >= 1.0f)) {
      const Vec3 p = point_at(l, f, a, q) +
                     (l.first == f ? Vec3::Zero()
                                   : Vec3(q * (leg_.point_offset[l.point][l.first] - leg_.point_offset[l.point][f])));
      l.at = Vec3(p.x(), ground_y(ground_, p, project_, floor_.height(p)) + leg_.clearance[l.point], p.z()) -
             l.glide_at(f);
    }
}

void FootSettle::settle(int f, Vec3& a, Quat& q) {
  Vec3 c;
  refit(f, a, q, c);
  update_toe_share(f);
  FitPoints fp = gather(f, a, q);
  const int P = static_cast<int>(leg_.point_offset.size());
  Vec3 along = a + q * leg_.point_offset[P - 1][f] - (a + q * leg_.point_offset[0][f]);
  along.y() = 0.0f;
  if (along.norm() < 1e-4f) return;
  along.normalize();
  const Vec3 side = along.cross(Vec3::UnitY());
  // While only one point is down the tilt is free: after a lift the foot keeps the last tilt
  // correction while it rolls on one point (fading it back would turn the foot about that point
  // and slide the others' spots).
  if (fp.points.size() == 1 && (fp.ramps.empty() || release_)) {
    if (has_held_) {
      turn_foot(held_, c, along, side, a, q);
      refit(f, a, q, c);
    }
    for (const Lock& l : locks_)
      if (in_fit(l, f)) fp.points[0] = point_at(l, f, a, q);
  }
  if (others_ < 2) side_ref_ = Vec3::Zero();
  const Vec3 total = tilt_onto_plane(f, a, q, c, along, side, fp);
  if (fp.points.size() >= 2) held_ = total, has_held_ = true;
  hand_back_to_tip(f, a, q);
  relock(f, a, q, side);
}

}  // namespace rigless
