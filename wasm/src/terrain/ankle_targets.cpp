#include "ankle_targets.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "blend_math.h"
#include "foot_swing.h"

namespace rigless {
namespace {

struct Lock {
  int point, first, last;  // a run of frames in which one foot point is down
  Vec3 at;                 // where it was put down: ground + clearance under it
};

// A foot put down across a step edge (a point held over a higher or lower tread than the
// others) is moved along its own length, by the least of up to 30 cm, until every point that
// is down stands on one level, 3 cm clear of an edge, and no point that is up would be below
// the ground there; zero when it already does or no move helps. Down points are sampled at
// the start, middle and end of each lock, up points every 4 frames of the phase and on the
// frames just before and after it (a toe that sweeps forward as it lifts off must not go into
// the riser ahead), each with a margin around it.
Vec3 step_clear_shift(const LegMotion& leg, const std::vector<Lock>& locks, int first, int last, const Quat& slope,
                      const Vec3& carry, const Ground& ground, const CaptureFloor& floor, const ProjectOptions& project) {
  const int P = static_cast<int>(leg.point_offset.size());
  if (P < 2) return Vec3::Zero();
  auto at = [&](int k, int f) {
    return Vec3(leg.ankle_position[f] + carry + (slope * leg.ankle_rotation[f]).normalized() * leg.point_offset[k][f]);
  };
  std::vector<Vec3> down;
  struct Up {
    Vec3 p;
    float above;  // how far the input holds it over its own clearance
  };
  std::vector<Up> up;
  for (const Lock& l : locks)
    for (int f : {l.first, (l.first + l.last) / 2, l.last}) down.push_back(at(l.point, f));
  const int n = static_cast<int>(leg.ankle_position.size());
  auto add_up = [&](int f) {
    for (int k = 0; k < P; ++k)
      if (!leg.down[k][f]) up.push_back({at(k, f), leg.input_height[k][f] - leg.clearance[k]});
  };
  if (first > 0) add_up(first - 1);
  for (int f = first; f <= last; f += 4) add_up(f);
  if (last + 1 < n) add_up(last + 1);
  Vec3 along = at(P - 1, first) - at(0, first);
  along.y() = 0.0f;
  if (along.norm() < 1e-3f) return Vec3::Zero();
  along.normalize();
  // Each down point is tested a margin to either side along and across the foot as well, so
  // that a foot moved off an edge clears it (a point just over the edge flips between the
  // levels), also an edge the foot crosses at a slant.
  const float margin = 0.015f;
  const Vec3 side = along.cross(Vec3::UnitY());
  const Vec3 around[] = {Vec3::Zero(), along * margin, -along * margin, side * margin, -side * margin};
  // Levels are told apart from the plane that best fits the ground under the down points, so a
  // smooth slope or bump is one level: measured as the plain spread of heights, a foot on the
  // bumps' flanks (5 cm over 1 m) was moved up to 30 cm to a crest or trough, and its swing then
  // made that up at 6 cm per frame (CMU 02_01).
  auto fits = [&](const Vec3& shift, float& spread) {
    const Vec3 o = down[0] + shift;  // the plane's origin
    std::vector<Vec3> samples;
    samples.reserve(down.size() * 5);
    Eigen::Matrix3f A = Eigen::Matrix3f::Zero();
    Eigen::Vector3f b = Eigen::Vector3f::Zero();
    for (const Vec3& x : down)
      for (const Vec3& m : around) {
        const Vec3 y = x + shift + m;
        const Vec3 s(y.x(), ground_y(ground, y, project, floor.height(y)), y.z());
        const Eigen::Vector3f row(1.0f, s.x() - o.x(), s.z() - o.z());
        A += row * row.transpose();
        b += row * s.y();
        samples.push_back(s);
      }
    A(1, 1) += 1e-6f, A(2, 2) += 1e-6f;
    Eigen::Vector3f plane = A.ldlt().solve(b);
    if (!plane.allFinite()) plane = Eigen::Vector3f(samples[0].y(), 0.0f, 0.0f);
    auto level = [&](const Vec3& y) { return plane[0] + plane[1] * (y.x() - o.x()) + plane[2] * (y.z() - o.z()); };
    float lo = 1e30f, hi = -1e30f;
    for (const Vec3& s : samples) lo = std::min(lo, s.y() - level(s)), hi = std::max(hi, s.y() - level(s));
    spread = hi - lo;
    if (spread >= 0.02f) return false;
    for (const Up& u : up)
      for (const Vec3& m : around) {  // the margin too: a toe sweeping past a riser's top edge
        const Vec3 y = u.p + shift + m;
        if (ground_y(ground, y, project, floor.height(y)) > level(y) + hi + std::max(0.0f, u.above) + 0.01f) return false;
      }
    return true;
  };
  float spread = 0.0f;
  if (fits(Vec3::Zero(), spread)) return Vec3::Zero();
  for (int cm = 1; cm <= 30; ++cm)
    for (float sign : {-1.0f, 1.0f}) {
      const Vec3 shift = along * (sign * 0.01f * cm);
      if (fits(shift, spread)) return shift;
    }
  // No move keeps every up point clear: at least stand on one level.
  for (int cm = 0; cm <= 30; ++cm)
    for (float sign : {-1.0f, 1.0f}) {
      const Vec3 shift = along * (sign * 0.01f * cm);
      fits(shift, spread);
      if (spread < 0.02f) return shift;
    }
  return Vec3::Zero();
}

// The foot plane (§4.1.3, rolling by the rotation between the foot planes): the pitch (about
// the foot's side axis) and roll (about its length) that bring every down point k, at
// points[k] now, to heights[k], as a least-squares fit (weights[k]) with the held height
// change `lift`; roll is damped where the points lie nearly on one line. Returns (pitch, roll, lift).
Vec3 foot_plane_fit(const std::vector<Vec3>& points, const std::vector<float>& heights,
                    const std::vector<float>& weights, const Vec3& centre, const Vec3& along, const Vec3& side,
                    float roll_to = 0.0f) {
  Eigen::Matrix3f A = Eigen::Matrix3f::Zero();
  Eigen::Vector3f b = Eigen::Vector3f::Zero();
  for (size_t k = 0; k < points.size(); ++k) {
    const Vec3 v = points[k] - centre;
    const Eigen::Vector3f row(v.dot(along), v.dot(side), 1.0f);
    A += weights[k] * row * row.transpose();
    b += weights[k] * row * (heights[k] - points[k].y());
  }
  A(0, 0) += 1e-6f;  // (1 mm / m)^2: one point down leaves the input's pitch
  A(1, 1) += 4e-4f;  // (2 cm)^2: roll only where the down points span the foot's width
  b(1) += 4e-4f * roll_to;
  A(2, 2) += 1e-9f;
  const Eigen::Vector3f x = A.ldlt().solve(b);
  return x.allFinite() ? Vec3(x[0], x[1], x[2]) : Vec3::Zero();
}

// Turns a foot pose by pitch and roll about `centre` (side = along x up), so that to first
// order a point's height changes by pitch * its offset along the foot + roll * its offset to the side.
void turn_foot(const Vec3& pitch_roll, const Vec3& centre, const Vec3& along, const Vec3& side, Vec3& ankle, Quat& q) {
  const Vec3 axis = side * pitch_roll.x() - along * pitch_roll.y();
  const float angle = axis.norm();
  if (angle < 1e-9f) return;
  // side x along = up and along x side = -up (side = along x up): the small-angle model above.
  const Quat r(Eigen::AngleAxisf(angle, axis / angle));
  ankle = centre + r * (ankle - centre);
  q = (r * q).normalized();
}

}  // namespace

void ankle_targets(const LegMotion& leg, const Ground& ground, const CaptureFloor& floor,
                   const AnkleTargetOptions& options, AnkleTargets& out) {
  const int n = static_cast<int>(leg.ankle_position.size());
  const int P = static_cast<int>(leg.point_offset.size());
  out.position = leg.ankle_position;
  out.rotation = leg.ankle_rotation;
  out.pivot.assign(n, -1);
  auto any_down = [&](int f) {
    for (int k = 0; k < P; ++k)
      if (leg.down[k][f]) return true;
    return false;
  };
  auto point_at = [&](int k, int f, const Vec3& a, const Quat& q) -> Vec3 { return a + q * leg.point_offset[k][f]; };
  // Foot down: contact targets on every frame of each phase (a run of frames with any point down).
  std::vector<ContactPhase> phases;
  for (int f = 0; f < n; ++f) {
    if (!any_down(f)) continue;
    if (!phases.empty() && phases.back().last == f - 1) phases.back().last = f;
    else phases.push_back({f, f, Vec3::Zero()});
  }
  std::vector<Vec3> contact_pos(n);
  std::vector<Quat> contact_rot(n);
  const int B = std::max(1, options.blend_in);
  for (size_t pi = 0; pi < phases.size(); ++pi) {
    ContactPhase& ph = phases[pi];
    // The swing before a contact releases at most as much of the last contact's displacement
    // along the ground as the input ankle travels in it; the rest is carried into this contact,
    // which comes down that much nearer to where the last one held the foot, and a later swing
    // makes it up. A foot that shuffles after a turn on the spot (CMU 131_01: the turn slid the
    // input ball 9.5 cm, and the ankle then travels 1 cm in a two-frame lift) popped by the whole
    // displacement in those two frames.
    Vec3& carry = ph.carried;
    if (pi > 0) {
      const int e = phases[pi - 1].last;
      const float travel = ground_travel(leg.ankle_position, e, ph.first);
      Vec3 d = contact_pos[e] - leg.ankle_position[e];
      d.y() = 0.0f;
      if (d.norm() > travel) carry = d * (1.0f - travel / d.norm());
    }
    // Every run of a point being down inside the phase locks that point where it touched down.
    std::vector<Lock> locks;
    for (int k = 0; k < P; ++k)
      for (int f = ph.first; f <= ph.last; ++f) {
        if (!leg.down[k][f]) continue;
        int e = f;
        while (e + 1 <= ph.last && leg.down[k][e + 1]) ++e;
        locks.push_back({k, f, e, Vec3::Zero()});
        f = e;
      }
    std::sort(locks.begin(), locks.end(), [](const Lock& a, const Lock& b) { return a.first < b.first; });
    const int s = ph.first;
    const Vec3 p0 = point_at(locks[0].point, s, leg.ankle_position[s], leg.ankle_rotation[s]);
    Vec3 normal;
    ground_y(ground, p0, options.project, floor.height(p0), &normal);
    const Quat slope = Quat::FromTwoVectors(floor.normal(), normal);  // at contact the foot takes the ground's slope
    const Vec3 shift = carry + step_clear_shift(leg, locks, s, ph.last, slope, carry, ground, floor, options.project);
    // Across: the ankle is the weighted mean of what each lock asks for, each lock fading in
    // after its touch-down and out before its lift, so the foot rolls heel -> ball -> toe
    // without jumps and a single point down is held exactly.
    auto weight = [&](const Lock& l, int f) {
      return 1e-3f + smoothstep(float(std::min(f - l.first, l.last - f) + 1) / float(B + 1));
    };
    // The bent toe's tip moves on the foot as the input bends the toe (the toe bend holds it on
    // its spot), so while two rigid points (heel, ball) hold the foot it gives way to them: its
    // weight fades as the weaker of the two settles, and it joins the fit as the point of a rigid
    // foot where it touched down (its offset then) as far as a rigid point holds the foot.
    auto rigid_weights = [&](int f, size_t count, float& w1, float& w2) {
      w1 = w2 = 0.0f;
      for (size_t i = 0; i < count; ++i) {
        const Lock& l = locks[i];
        if (l.point == leg.bent_toe || f < l.first || f > l.last) continue;
        const float w = weight(l, f);
        if (w > w1) w2 = w1, w1 = w;
        else w2 = std::max(w2, w);
      }
    };
    // How far the bent toe's tip keeps the heading it touched down with: in as a rigid point
    // settles after its touch-down, held while one stays down, out over the blend frames after
    // the last one lifts. The input turns the toe sideways on the foot as well as bending it
    // (CMU 131_01); followed as the rigid points fade before their lift, that turned the foot
    // about the vertical and swung the rising heel 5 mm round the ball.
    auto toe_hold = [&](int f, size_t count) {
      float h = 0.0f;
      for (size_t i = 0; i < count; ++i) {
        const Lock& l = locks[i];
        if (l.point == leg.bent_toe || f < l.first) continue;
        h = std::max(h, f <= l.last ? smoothstep(float(f - l.first + 1) / float(B + 1))
                                    : 1.0f - smoothstep(float(f - l.last) / float(B + 1)));
      }
      return h;
    };
    // Along the ground the foot is the rigid fit (a turn about the vertical and a shift) of its
    // locked points onto their locks, so a foot that turns in the input stays planted.
    // One point down leaves the turn about the vertical free. In the placement pass (held given)
    // the turn its locks last asked for fades out over the blend frames: back at the input
    // heading at once, a foot turning on the spot on its ball would swing its heel round as the
    // toe lifts (CMU 131_01: 3.6 cm in one frame); held on, a long turn on the ball would leave
    // the foot far off its input when it lifts.
    struct HeldTurn {
      Quat turn = Quat::Identity();
      int frame = 0;  // the last frame whose locks fixed the turn
    };
    auto ankle_from = [&](int f, Quat& q, size_t count, Vec3& a, Vec3& centre, HeldTurn* held = nullptr) {
      Vec3 sum = Vec3::Zero(), csum = Vec3::Zero(), psum = Vec3::Zero();
      float wsum = 0.0f, best = 0.0f, w1, w2;
      rigid_weights(f, count, w1, w2);
      auto fit_weight = [&](const Lock& l) { return weight(l, f) * (l.point == leg.bent_toe ? 1.0f - std::min(1.0f, w2) : 1.0f); };
      const float hold = toe_hold(f, count);
      // The ball's lock while it is down (and over the blend frames after): the tip's reach
      // along the ground from it is the two locks' distance.
      const Lock* ball_lock = nullptr;
      float reach_share = 0.0f;
      for (size_t i = 0; i < count; ++i) {
        const Lock& l = locks[i];
        if (l.point != leg.bent_toe_ball || f < l.first) continue;
        const float c = f <= l.last ? 1.0f : 1.0f - smoothstep(float(f - l.last) / float(B + 1));
        if (c > reach_share) reach_share = c, ball_lock = &l;
      }
      auto offset = [&](const Lock& l) -> Vec3 {
        const std::vector<Vec3>& o = leg.point_offset[l.point];
        if (l.point != leg.bent_toe) return o[f];
        // The tip's bend (its rise over the ball) follows the rigid points' weight; its heading
        // about the vertical is held while one of them is down (see toe_hold).
        const Vec3 ball = leg.point_offset[leg.bent_toe_ball][f];
        const Vec3 bent = o[f] + std::min(1.0f, w1) * (o[l.first] - o[f]);
        const Vec3 bend = q * (bent - ball);
        const Vec3 heading = q * (o[f] + hold * (o[l.first] - o[f]) - ball);
        float h = std::hypot(bend.x(), bend.z());
        const float g = std::hypot(heading.x(), heading.z()), r = bend.norm();
        if (h < 1e-6f || g < 1e-6f) return bent;
        // While the ball is down too, the toe bends so that the tip reaches its lock from the
        // ball's: the input's own toe bend (CMU 131_01 curls the toe as the heel lifts) would
        // otherwise pull the ball 5 mm off its lock as the tip's weight grows.
        float y = bend.y();
        if (ball_lock) {
          const Vec3 d = l.at - ball_lock->at;
          const float reach = std::hypot(d.x(), d.z());
          if (reach < r) {
            h += reach_share * (reach - h);
            y = std::copysign(std::sqrt(std::max(0.0f, r * r - h * h)), bend.y());
          }
        }
        const Vec3 turned(heading.x() * h / g, y, heading.z() * h / g);
        return Vec3(ball + q.inverse() * turned);
      };
      for (size_t i = 0; i < count; ++i) {
        const Lock& l = locks[i];
        if (f < l.first || f > l.last) continue;
        const float w = fit_weight(l);
        sum += w * (l.at - q * offset(l));
        csum += w * l.at;
        wsum += w;
        if (w > best) best = w, out.pivot[f] = l.point;
      }
      if (wsum <= 0.0f) return false;
      a = sum / wsum;
      centre = csum / wsum;
      for (size_t i = 0; i < count; ++i) {
        const Lock& l = locks[i];
        if (f >= l.first && f <= l.last) psum += fit_weight(l) * (a + q * offset(l));
      }
      const Vec3 pc = psum / wsum;
      float dot = 0.0f, cross = 0.0f;
      for (size_t i = 0; i < count; ++i) {
        const Lock& l = locks[i];
        if (f < l.first || f > l.last) continue;
        const float w = fit_weight(l);
        const Vec3 u = a + q * offset(l) - pc, v = l.at - centre;
        dot += w * (v.x() * u.x() + v.z() * u.z());
        cross += w * (v.x() * u.z() - v.z() * u.x());
      }
      // One point (or points on one spot) leaves the turn undefined: atan2 of rounding noise
      // would spin the foot about the vertical.
      const bool free = std::hypot(dot, cross) < 1e-6f * wsum;
      if (free && !held) return true;
      const float fade = held ? 1.0f - smoothstep(float(f - held->frame) / float(B + 1)) : 0.0f;
      const Quat yaw = free ? Quat::Identity().slerp(fade, held->turn)
                            : Quat(Eigen::AngleAxisf(std::atan2(cross, dot), Vec3::UnitY()));
      if (held && !free) *held = {yaw, f};
      Vec3 d = yaw * (a - pc);
      a = Vec3(centre.x() + d.x(), a.y(), centre.z() + d.z());
      q = (yaw * q).normalized();
      return true;
    };
    size_t placed = 0;
    HeldTurn held_turn;
    for (int f = s; f <= ph.last; ++f) {
      const Quat q0 = (slope * leg.ankle_rotation[f]).normalized();
      for (; placed < locks.size() && locks[placed].first == f; ++placed) {
        Lock& l = locks[placed];
        Vec3 a = leg.ankle_position[f] + shift, c;
        Quat q = q0;
        HeldTurn turn = held_turn;
        ankle_from(f, q, placed, a, c, &turn);
        const Vec3 p = a + q * leg.point_offset[l.point][f];
        l.at = Vec3(p.x(), ground_y(ground, p, options.project, floor.height(p)) + leg.clearance[l.point], p.z());
      }
      Vec3 a = leg.ankle_position[f], c;
      Quat q = q0;
      ankle_from(f, q, placed, a, c, &held_turn);
      contact_rot[f] = q;
      contact_pos[f] = a;
    }
    if (P < 2) {
      for (int f = s; f <= ph.last; ++f) contact_pos[f].y() = locks[0].at.y() - (contact_rot[f] * leg.point_offset[locks[0].point][f]).y();
      continue;
    }
    // Height and tilt: the foot plane through the down points at their clearances. While only one
    // point is down the tilt is free: a point about to touch down joins the fit over B frames
    // with a target fading from where the foot would hold it to its lock, so the foot tilts onto
    // it without a jump; after a lift the foot keeps the last tilt correction while it rolls on
    // one point (fading it back would turn the foot about that point and slide the others' spots).
    // Every turn is followed by the rigid fit along the ground again (the height kept): on a
    // slope a turn about the centre moves the points along the ground too (by the turn times
    // their height over the centre), which would slide the locked points.
    Vec3 held = Vec3::Zero();  // (pitch, roll) correction on the last frame with 2+ points down
    // While two rigid points (heel and ball) hold the foot, it keeps the roll it had when the
    // second came down: the roll is damped towards that instead of the input's. The ball sits
    // over the heel-toe line (2.6 cm on CMU 131_01), so the input rolling the planted foot moved
    // the ball sideways against the heel, and the fit turned the foot about the vertical by up
    // to 2.3 degrees as the heel's lock faded (the heel moved 5 mm before it lifted).
    Vec3 side_ref = Vec3::Zero();  // the foot's side axis then, in the foot's frame
    bool has_held = false;
    float toe_share = 1.0f;    // the bent toe's weight in the fit: once out, it stays out while others are down
    const Lock* last_alone = nullptr;  // the rigid point that last held the foot alone, the toe released
    for (int f = s; f <= ph.last; ++f) {
      Vec3& a = contact_pos[f];
      Quat& q = contact_rot[f];
      Vec3 c;
      auto refit = [&]() {
        const float y = a.y();
        ankle_from(f, q, locks.size(), a, c);
        a.y() = y;
      };
      refit();
      std::vector<Vec3> pts;
      std::vector<float> heights, weights;
      std::vector<std::pair<const Lock*, float>> ramps;  // lock, share of its target
      // The bent toe leaves the fit as two other locks (heel and ball) settle after their touch
      // down (weight 1 - the least of their weights; settled from the start when down on the
      // first analysed frame, a clip that starts standing), as they then fix the pitch alone. While
      // only one of them is down (the heel lifted, or the ball came down first) the toe stays
      // out: the foot keeps its pitch and the toe bend rests the tip. A tip that the input bends
      // below its clearance would otherwise tilt the whole foot onto it, heel down and ball up
      // (CMU 131_01 rolling on the ball: the ball 6.5 cm over its lock); a heel touching down
      // again meanwhile does not bring it back.
      int others = 0;
      float settled = 1.0f;
      for (const Lock& l : locks)
        if (l.point != leg.bent_toe && f >= l.first && f <= l.last)
          ++others, settled = std::min(settled, l.first <= options.first ? 1.0f : smoothstep(float(f - l.first + 1) / float(B + 1)));
      const bool release = leg.bent_toe >= 0 && others == 1;
      toe_share = others == 0 ? 1.0f : release ? 0.0f : std::min(toe_share, 1.0f - settled);
      auto toe_out = [&](const Lock& l) { return l.point == leg.bent_toe && toe_share <= 1e-4f; };
      auto in_fit = [&](const Lock& l) { return f >= l.first && f <= l.last && !toe_out(l); };
      for (const Lock& l : locks) {
        if (toe_out(l)) continue;
        if (f >= l.first && f <= l.last) {
          pts.push_back(point_at(l.point, f, a, q));
          heights.push_back(l.at.y());
          weights.push_back(l.point == leg.bent_toe ? toe_share : 1.0f);
        } else if (f < l.first && f >= l.first - B) {
          ramps.push_back({&l, smoothstep(float(f - (l.first - B - 1)) / float(B + 1))});
        }
      }
      Vec3 along = point_at(P - 1, f, a, q) - point_at(0, f, a, q);
      along.y() = 0.0f;
      if (along.norm() < 1e-4f) continue;
      along.normalize();
      const Vec3 side = along.cross(Vec3::UnitY());
      if (pts.size() == 1 && (ramps.empty() || release)) {
        if (has_held) {
          turn_foot(held, c, along, side, a, q);
          refit();
        }
        for (const Lock& l : locks)
          if (in_fit(l)) pts[0] = point_at(l.point, f, a, q);
      }
      Vec3 total = Vec3::Zero();
      if (others < 2) side_ref = Vec3::Zero();
      auto roll_back = [&]() {  // the roll that levels the side axis heel and ball came down with
        if (side_ref == Vec3::Zero()) return 0.0f;
        return -std::asin(std::clamp(Vec3(q * side_ref).y(), -1.0f, 1.0f));
      };
      for (int pass = 0; pass < 2; ++pass) {
        std::vector<Vec3> all = pts;
        std::vector<float> target = heights, w_all = weights;
        if (pts.size() == 1 && !ramps.empty()) {  // where the down point alone would put the others
          Vec3 a1 = a;
          Quat q1 = q;
          const Vec3 x = foot_plane_fit(pts, heights, weights, c, along, side, roll_back());
          turn_foot(x, c, along, side, a1, q1);
          a1.y() += x.z();
          for (const auto& [l, w] : ramps) {
            const float free = point_at(l->point, f, a1, q1).y();
            all.push_back(point_at(l->point, f, a, q));
            target.push_back(free + w * (l->at.y() - free));
            w_all.push_back(1.0f);
          }
        }
        const Vec3 x = foot_plane_fit(all, target, w_all, c, along, side, roll_back());
        turn_foot(x, c, along, side, a, q);
        a.y() += x.z();
        refit();
        total += Vec3(x.x(), x.y(), 0.0f);
        size_t i = 0;
        for (const Lock& l : locks)
          if (in_fit(l)) pts[i++] = point_at(l.point, f, a, q);
      }
      if (pts.size() >= 2) held = total, has_held = true;
      // The bent toe's tip back in the fit alone after a release (the ball lifted last) would put
      // the input's bent toe on its height at once: the foot dropped 8 mm in one frame and turned
      // up about the tip, 29 mm along the ground (CMU 02_01 on the bumps). The height moves there
      // over the blend frames from where the lifted point's lock held it.
      if (release) last_alone = nullptr;
      for (const Lock& l : locks)
        if (release && in_fit(l)) last_alone = &l;
      if (others == 0 && last_alone && f > last_alone->last && f <= last_alone->last + B) {
        const float held_y = a.y() + last_alone->at.y() - point_at(last_alone->point, f, a, q).y();
        a.y() += (1.0f - smoothstep(float(f - last_alone->last) / float(B + 1))) * (held_y - a.y());
      }
      if (others >= 2 && side_ref == Vec3::Zero()) side_ref = q.inverse() * side;
      // A point touching down is locked where the tilted foot puts it, not where the untilted
      // fit did, so the foot does not slide onto the lock as its weight grows.
      // While two rigid points hold the foot, the bent toe's lock follows the tip of the rigid
      // foot (its touch-down offset): as the foot settles its pitch moves that tip a few mm, and
      // a lock left where the tip first touched would turn the foot as the heel's weight fades
      // (CMU 131_01: the heel swung 7 mm round the ball before it lifted).
      float w1, w2;
      rigid_weights(f, locks.size(), w1, w2);
      for (Lock& l : locks)
        if (l.first == f || (l.point == leg.bent_toe && f > l.first && f <= l.last && w2 >= 1.0f)) {
          const Vec3 p = point_at(l.point, f, a, q) +
                         (l.first == f ? Vec3::Zero() : Vec3(q * (leg.point_offset[l.point][l.first] - leg.point_offset[l.point][f])));
          l.at = Vec3(p.x(), ground_y(ground, p, options.project, floor.height(p)) + leg.clearance[l.point], p.z());
        }
    }
  }

  for (const ContactPhase& ph : phases)
    for (int f = ph.first; f <= ph.last; ++f) {
      out.position[f] = contact_pos[f];
      out.rotation[f] = contact_rot[f];
    }
  blend_swings(leg, phases, contact_pos, contact_rot, options, out);
  keep_clear(leg, ground, floor, options, out);
}

}  // namespace rigless
