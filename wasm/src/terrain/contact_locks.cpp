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
      locks.push_back({k, f, e, Vec3::Zero()});
      f = e;
    }
  std::sort(locks.begin(), locks.end(), [](const Lock& a, const Lock& b) { return a.first < b.first; });
  return locks;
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
