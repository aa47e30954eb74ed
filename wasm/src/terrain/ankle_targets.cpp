#include "ankle_targets.h"

#include <algorithm>
#include <cmath>

namespace rigless {
namespace {

float smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

// Ground height under p, searching the window around p; `fallback` when nothing is there.
float ground_y(const Ground& g, const Vec3& p, const ProjectOptions& o, float fallback, Vec3* normal = nullptr) {
  const GroundHit h = project_to_ground(g, p, o);
  if (normal) *normal = h.hit ? h.normal : Vec3::UnitY();
  return h.hit ? h.point.y() : fallback;
}

// A foot put down across a step edge (part of it over a higher or lower tread at the start,
// middle or end of the contact) is moved along its own length, by the least of up to 30 cm,
// until all its points stand on one level throughout, 3 cm clear of an edge; zero when it already does or no move helps.
Vec3 step_clear_shift(const LegMotion& leg, int first, int last, const Quat& slope, const Ground& ground,
                      const CaptureFloor& floor, const ProjectOptions& project) {
  const int P = static_cast<int>(leg.point_offset.size());
  if (P < 2) return Vec3::Zero();
  std::vector<Vec3> p;
  for (int f : {first, (first + last) / 2, last}) {
    const Quat q = (slope * leg.ankle_rotation[f]).normalized();
    for (int k = 0; k < P; ++k) p.push_back(leg.ankle_position[f] + q * leg.point_offset[k][f]);
  }
  Vec3 along = p[P - 1] - p[0];
  along.y() = 0.0f;
  if (along.norm() < 1e-3f) return Vec3::Zero();
  along.normalize();
  // Each point is tested a margin to either side along the foot as well, so that a foot moved
  // off an edge clears it (a point just over the edge flips between the levels frame to frame).
  const float margin = 0.03f;
  auto spread = [&](const Vec3& shift) {
    float lo = 1e30f, hi = -1e30f;
    for (const Vec3& x : p)
      for (float m : {-margin, 0.0f, margin}) {
        const Vec3 y = x + shift + along * m;
        const float g = ground_y(ground, y, project, floor.height(y));
        lo = std::min(lo, g), hi = std::max(hi, g);
      }
    return hi - lo;
  };
  if (spread(Vec3::Zero()) < 0.03f) return Vec3::Zero();
  for (int cm = 1; cm <= 30; ++cm)
    for (float sign : {-1.0f, 1.0f}) {
      const Vec3 shift = along * (sign * 0.01f * cm);
      if (spread(shift) < 0.03f) return shift;
    }
  return Vec3::Zero();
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
  // Where the point must not go below: its clearance over the ground, or less where the input
  // itself dips below its clearance.
  auto floor_of = [&](int k, int f, const Vec3& p) {
    const float g = ground_y(ground, p, options.project, floor.height(p));
    return g + std::min(leg.clearance[k], leg.input_height[k][f]);
  };

  // Foot down: contact targets on every frame of each phase (a run of frames with any point down).
  struct Phase {
    int first, last;
  };
  std::vector<Phase> phases;
  for (int f = 0; f < n; ++f) {
    if (!any_down(f)) continue;
    if (!phases.empty() && phases.back().last == f - 1) phases.back().last = f;
    else phases.push_back({f, f});
  }
  std::vector<Vec3> contact_pos(n);
  std::vector<Quat> contact_rot(n);
  const int B = std::max(1, options.blend_in);
  struct Lock {
    int point, first, last;
    Vec3 at;       // where the point was put down: ground + clearance under it
    float settle;  // height it still had over that when it was locked, blended away over B frames
  };
  for (const Phase& ph : phases) {
    // Every run of a point being down inside the phase locks that point where it touched down;
    // the ankle is the weighted mean of what each lock asks for, each lock fading in after its
    // touch-down and out before its lift, so the foot rolls heel -> ball -> toe without jumps and
    // a single point down is held exactly.
    std::vector<Lock> locks;
    for (int k = 0; k < P; ++k)
      for (int f = ph.first; f <= ph.last; ++f) {
        if (!leg.down[k][f]) continue;
        int e = f;
        while (e + 1 <= ph.last && leg.down[k][e + 1]) ++e;
        locks.push_back({k, f, e, Vec3::Zero(), 0.0f});
        f = e;
      }
    std::sort(locks.begin(), locks.end(), [](const Lock& a, const Lock& b) { return a.first < b.first; });
    const int s = ph.first;
    const Vec3 p0 = point_at(locks[0].point, s, leg.ankle_position[s], leg.ankle_rotation[s]);
    Vec3 normal;
    ground_y(ground, p0, options.project, floor.height(p0), &normal);
    const Quat slope = Quat::FromTwoVectors(floor.normal(), normal);  // at contact the foot takes the ground's slope
    const Vec3 shift = step_clear_shift(leg, s, ph.last, slope, ground, floor, options.project);
    auto weight = [&](const Lock& l, int f) {
      return 1e-3f + smoothstep(float(std::min(f - l.first, l.last - f) + 1) / float(B + 1));
    };
    auto ankle_from = [&](int f, const Quat& q, size_t count, Vec3& a) {
      Vec3 sum = Vec3::Zero();
      float wsum = 0.0f, best = 0.0f;
      for (size_t i = 0; i < count; ++i) {
        const Lock& l = locks[i];
        if (f < l.first || f > l.last) continue;
        const float w = weight(l, f);
        const float settle = l.settle * (1.0f - smoothstep(float(f - l.first) / B));
        sum += w * (l.at + Vec3(0, settle, 0) - q * leg.point_offset[l.point][f]);
        wsum += w;
        if (w > best) best = w, out.pivot[f] = l.point;
      }
      if (wsum > 0.0f) a = sum / wsum;
      return wsum > 0.0f;
    };
    size_t placed = 0;
    for (int f = s; f <= ph.last; ++f) {
      const Quat q = (slope * leg.ankle_rotation[f]).normalized();
      for (; placed < locks.size() && locks[placed].first == f; ++placed) {
        Lock& l = locks[placed];
        Vec3 a = leg.ankle_position[f] + shift;
        const bool follows = ankle_from(f, q, placed, a);
        const Vec3 p = a + q * leg.point_offset[l.point][f];
        l.at = Vec3(p.x(), ground_y(ground, p, options.project, floor.height(p)) + leg.clearance[l.point], p.z());
        l.settle = follows ? p.y() - l.at.y() : 0.0f;
      }
      Vec3 a = leg.ankle_position[f];
      ankle_from(f, q, placed, a);
      contact_rot[f] = q;
      contact_pos[f] = a;
    }
  }

  // Foot up and the blends: the input target plus a fading share of the displacement that the
  // neighbouring contacts applied at their first / last frame.
  for (const Phase& ph : phases)
    for (int f = ph.first; f <= ph.last; ++f) {
      out.position[f] = contact_pos[f];
      out.rotation[f] = contact_rot[f];
    }
  for (size_t i = 0; i <= phases.size(); ++i) {
    const int gap_first = i == 0 ? 0 : phases[i - 1].last + 1;
    const int gap_last = i == phases.size() ? n - 1 : phases[i].first - 1;
    const int gap = gap_last - gap_first + 1;
    if (gap <= 0) continue;
    const bool has_prev = i > 0, has_next = i < phases.size();
    const int e = has_prev ? phases[i - 1].last : 0, s = has_next ? phases[i].first : 0;
    const Vec3 d_prev = has_prev ? Vec3(contact_pos[e] - leg.ankle_position[e]) : Vec3::Zero();
    const Vec3 d_next = has_next ? Vec3(contact_pos[s] - leg.ankle_position[s]) : Vec3::Zero();
    const Quat r_prev = has_prev ? Quat(contact_rot[e] * leg.ankle_rotation[e].inverse()) : Quat::Identity();
    const Quat r_next = has_next ? Quat(contact_rot[s] * leg.ankle_rotation[s].inverse()) : Quat::Identity();
    const int n_out = std::min(options.blend_out, gap), n_in = std::min(options.blend_in, gap);
    for (int f = gap_first; f <= gap_last; ++f) {
      const float w_out = has_prev && n_out > 0 ? 1.0f - smoothstep(float(f - e) / (n_out + 1)) : 0.0f;
      const float w_in = has_next && n_in > 0 ? smoothstep(1.0f - float(s - f) / (n_in + 1)) : 0.0f;
      const float keep = (1.0f - w_in) * w_out;
      out.position[f] = leg.ankle_position[f] + keep * d_prev + w_in * d_next;
      const Quat r = Quat::Identity().slerp(keep, r_prev).slerp(w_in, r_next);
      out.rotation[f] = (r * leg.ankle_rotation[f]).normalized();
    }
  }

  // Clearance: lift the ankle where a point would go below its floor; the lifts are dilated and
  // box-averaged over the blend window so they ramp in and out (and still cover every frame).
  std::vector<float> lift(n, 0.0f);
  for (int f = 0; f < n; ++f)
    for (int k = 0; k < P; ++k) {
      const Vec3 p = point_at(k, f, out.position[f], out.rotation[f]);
      const float extra = out.pivot[f] < 0 ? options.clearance : 0.0f;
      lift[f] = std::max(lift[f], floor_of(k, f, p) + extra - p.y());
    }
  const int r = std::max(1, std::max(options.blend_in, options.blend_out) / 2);
  std::vector<float> dilated(n, 0.0f), smooth(n, 0.0f);
  for (int f = 0; f < n; ++f)
    for (int i = std::max(0, f - r); i <= std::min(n - 1, f + r); ++i) dilated[f] = std::max(dilated[f], lift[i]);
  for (int f = 0; f < n; ++f) {
    float sum = 0.0f;
    int count = 0;
    for (int i = std::max(0, f - r); i <= std::min(n - 1, f + r); ++i) sum += dilated[i], ++count;
    smooth[f] = std::max(sum / count, lift[f]);
  }
  for (int f = 0; f < n; ++f) out.position[f].y() += smooth[f];
}

}  // namespace rigless
