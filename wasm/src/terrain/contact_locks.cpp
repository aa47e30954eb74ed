#include "contact_locks.h"

#include <algorithm>
#include <cmath>

#include "blend_math.h"

namespace rigless {

std::vector<ContactPhase> contact_phases(const LegMotion& leg) {
  const int n = static_cast<int>(leg.ankle_position.size());
  auto any_down = [&](int f) {
    for (const std::vector<uint8_t>& d : leg.down)
      if (d[f]) return true;
    return false;
  };
  std::vector<ContactPhase> phases;
  for (int f = 0; f < n; ++f) {
    if (!any_down(f)) continue;
    if (!phases.empty() && phases.back().last == f - 1) phases.back().last = f;
    else phases.push_back({f, f, Vec3::Zero()});
  }
  return phases;
}

std::vector<Lock> phase_locks(const LegMotion& leg, const ContactPhase& ph) {
  std::vector<Lock> locks;
  for (int k = 0; k < static_cast<int>(leg.down.size()); ++k)
    for (int f = ph.first; f <= ph.last; ++f) {
      if (!leg.down[k][f]) continue;
      int e = f;
      while (e + 1 <= ph.last && leg.down[k][e + 1]) ++e;
      locks.push_back({k, f, e, Vec3::Zero(), {}});
      f = e;
    }
  std::sort(locks.begin(), locks.end(), [](const Lock& a, const Lock& b) { return a.first < b.first; });
  return locks;
}

void add_glides(const LegMotion& leg, const Vec3& normal, std::vector<Lock>& locks) {
  if (leg.point_slow.empty() || !(normal.y() > 1e-3f)) return;
  // A step from f - 1 to f in which point k is held: slow in the input at both ends.
  auto held = [&](int k, int f) { return leg.point_slow[k][f - 1] && leg.point_slow[k][f]; };
  for (Lock& l : locks) {
    l.glide.assign(l.last - l.first + 1, Vec3::Zero());
    auto point = [&](int f) {
      return Vec3(leg.ankle_position[f] + leg.ankle_rotation[f] * leg.point_offset[l.point][f]);
    };
    for (int f = l.first + 1; f <= l.last; ++f) {
      // Held by the input, or by another point held on it: the foot is rigid, so the point
      // moving on would slide the held one.
      bool stays = held(l.point, f);
      for (const Lock& o : locks) stays = stays || (&o != &l && f > o.first && f <= o.last && held(o.point, f));
      Vec3 d = Vec3::Zero();
      if (!stays) {
        d = point(f) - point(f - 1);
        d.y() = -(normal.x() * d.x() + normal.z() * d.z()) / normal.y();
      }
      l.glide[f - l.first] = l.glide[f - 1 - l.first] + d;
    }
  }
}

Vec3 carried_displacement(const LegMotion& leg, const ContactPhase& before, const ContactPhase& phase,
                          const std::vector<Vec3>& contact_pos) {
  const int e = before.last;
  const float travel = ground_travel(leg.ankle_position, e, phase.first);
  Vec3 d = contact_pos[e] - leg.ankle_position[e];
  d.y() = 0.0f;
  return d.norm() > travel ? Vec3(d * (1.0f - travel / d.norm())) : Vec3::Zero();
}

float lock_weight(const Lock& l, int f, int blend) {
  return 1e-3f + smoothstep(float(std::min(f - l.first, l.last - f) + 1) / float(blend + 1));
}

}  // namespace rigless
