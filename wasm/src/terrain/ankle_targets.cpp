#include "ankle_targets.h"

#include <algorithm>

#include "blend_math.h"
#include "contact_fit.h"
#include "contact_locks.h"
#include "foot_settle.h"
#include "foot_swing.h"
#include "step_clear.h"

namespace rigless {
namespace {

struct ContactPoses {
  std::vector<Vec3> position;  // #frames, set inside the phases
  std::vector<Quat> rotation;
};

// Where a point that comes down alone is locked: the spot nearest, over its contact (weighted as
// its lock is), to where the input has it, so that a capture sliding the point by a few cm over
// its stance is held at the middle of that slide rather than its start. A point that comes down
// while others hold the foot is locked where the foot puts it, which keeps the foot rigid.
Vec3 settled_spot(const LegMotion& leg, const Lock& l, const Quat& slope, const Vec3& shift, int blend) {
  Vec3 sum = Vec3::Zero();
  float wsum = 0.0f;
  for (int g = l.first; g <= l.last; ++g) {
    const float w = lock_weight(l, g, blend);
    sum += w * (leg.ankle_position[g] + shift +
                (slope * leg.ankle_rotation[g]).normalized() * leg.point_offset[l.point][g] - l.glide_at(g));
    wsum += w;
  }
  return sum / wsum;
}

// A gliding lock stays on the ground: each spot it glides to at the point's clearance over the
// ground under it (the glide is along the ground's slope at the touch-down, which a curved ground
// leaves).
void glide_on_ground(const Ground& ground, const CaptureFloor& floor, const ProjectOptions& project, float clearance,
                     Lock& l) {
  for (size_t i = 1; i < l.glide.size(); ++i) {
    Vec3& g = l.glide[i];
    if (g.x() == l.glide[i - 1].x() && g.z() == l.glide[i - 1].z()) {
      g.y() = l.glide[i - 1].y();
      continue;
    }
    const Vec3 p = l.at + g;
    g.y() = ground_y(ground, p, project, floor.height(p)) + clearance - l.at.y();
  }
}

// Locks each point where it touches down (the ground under the foot fitted onto the locks placed
// before it, plus the point's clearance) and fits the foot along the ground onto its locks on
// every frame of the phase.
void place_phase(const LegMotion& leg, const Ground& ground, const CaptureFloor& floor,
                 const AnkleTargetOptions& options, const ContactFit& fit, const ContactPhase& ph, const Quat& slope,
                 const Vec3& shift, std::vector<Lock>& locks, ContactPoses& poses) {
  const int B = std::max(1, options.blend_in);
  size_t placed = 0;
  ContactFit::HeldTurn held_turn;
  for (int f = ph.first; f <= ph.last; ++f) {
    const Quat q0 = (slope * leg.ankle_rotation[f]).normalized();
    for (; placed < locks.size() && locks[placed].first == f; ++placed) {
      Lock& l = locks[placed];
      Vec3 a = leg.ankle_position[f] + shift, c;
      Quat q = q0;
      ContactFit::HeldTurn turn = held_turn;
      const bool held_by_others = fit.fit(f, q, placed, a, c, &turn);
      const Vec3 p =
          held_by_others ? Vec3(a + q * leg.point_offset[l.point][f]) : settled_spot(leg, l, slope, shift, B);
      l.at = Vec3(p.x(), ground_y(ground, p, options.project, floor.height(p)) + leg.clearance[l.point], p.z());
      glide_on_ground(ground, floor, options.project, leg.clearance[l.point], l);
    }
    Vec3 a = leg.ankle_position[f], c;
    Quat q = q0;
    fit.fit(f, q, placed, a, c, &held_turn);
    poses.rotation[f] = q;
    poses.position[f] = a;
  }
}

// One contact phase: the carried displacement, the locks, the ground's slope and a shift off a
// step edge, then the placement along the ground and the settle onto the foot plane.
void contact_phase(const LegMotion& leg, const Ground& ground, const CaptureFloor& floor,
                   const AnkleTargetOptions& options, const ContactPhase* before, ContactPhase& ph, ContactPoses& poses,
                   std::vector<int>& pivot) {
  const int B = std::max(1, options.blend_in);
  if (before) ph.carried = carried_displacement(leg, *before, ph, poses.position);
  std::vector<Lock> locks = phase_locks(leg, ph);
  const int s = ph.first;
  const Vec3 p0 = leg.ankle_position[s] + leg.ankle_rotation[s] * leg.point_offset[locks[0].point][s];
  Vec3 normal;
  ground_y(ground, p0, options.project, floor.height(p0), &normal);
  const Quat slope = Quat::FromTwoVectors(floor.normal(), normal);  // at contact the foot takes the ground's slope
  add_glides(leg, normal, locks);
  const Vec3 shift =
      ph.carried + step_clear_shift(leg, locks, s, ph.last, slope, ph.carried, ground, floor, options.project);
  const ContactFit fit(leg, locks, B, pivot);
  place_phase(leg, ground, floor, options, fit, ph, slope, shift, locks, poses);
  if (leg.point_offset.size() < 2) {
    for (int f = s; f <= ph.last; ++f)
      poses.position[f].y() =
          locks[0].on(std::min(f, locks[0].last)).y() - (poses.rotation[f] * leg.point_offset[locks[0].point][f]).y();
    return;
  }
  FootSettle settle(leg, locks, fit, B, options.first, ground, floor, options.project);
  for (int f = s; f <= ph.last; ++f) settle.settle(f, poses.position[f], poses.rotation[f]);
}

}  // namespace

void ankle_targets(const LegMotion& leg, const Ground& ground, const CaptureFloor& floor,
                   const AnkleTargetOptions& options, AnkleTargets& out) {
  const int n = static_cast<int>(leg.ankle_position.size());
  out.position = leg.ankle_position;
  out.rotation = leg.ankle_rotation;
  out.pivot.assign(n, -1);
  std::vector<ContactPhase> phases = contact_phases(leg);
  ContactPoses poses{std::vector<Vec3>(n), std::vector<Quat>(n)};
  for (size_t i = 0; i < phases.size(); ++i)
    contact_phase(leg, ground, floor, options, i > 0 ? &phases[i - 1] : nullptr, phases[i], poses, out.pivot);
  for (const ContactPhase& ph : phases)
    for (int f = ph.first; f <= ph.last; ++f) {
      out.position[f] = poses.position[f];
      out.rotation[f] = poses.rotation[f];
    }
  blend_swings(leg, phases, poses.position, poses.rotation, options, out);
  keep_clear(leg, ground, floor, options, out);
}

}  // namespace rigless
