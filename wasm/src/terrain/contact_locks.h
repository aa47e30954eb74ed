// Foot down (§4.1.3), the bookkeeping: the contact phases of one foot (runs of frames with any
// of its points down) and, inside each, the locks (runs of one point down), each held where the
// point was put down.
#pragma once
#include <vector>

#include "ankle_targets.h"

namespace rigless {

// A run of frames with any point of the foot down, and the displacement along the ground it
// carried from the contact before (a swing too short to release it).
struct ContactPhase {
  int first, last;
  Vec3 carried = Vec3::Zero();
};

// A run of frames in which one foot point is down, and where it stands: the ground under the
// point where it touched down, plus the point's clearance, and how far it glides from there.
// The lock holds the point only while the input holds it too (slower than kSlowSpeed, the drift
// measure's contact rule, motion.h); where the input moves the point on (a foot rolling onto its
// ball), the point goes with it, along the ground. On the clip's own floor the lock then leaves
// the input as it is but for the slide of its slow stretches.
struct Lock {
  int point, first, last;
  Vec3 at = Vec3::Zero();
  std::vector<Vec3> glide;  // #(last - first + 1) from `at` (empty: none)
  Vec3 on(int f) const { return glide.empty() ? at : Vec3(at + glide[f - first]); }
  Vec3 glide_at(int f) const { return glide.empty() ? Vec3::Zero() : glide[f - first]; }
};

// Each lock's glide: the input point's moves between frames of which either is fast, along the
// ground of normal `normal` (the ground under the touch-down).
void add_glides(const LegMotion& leg, const Vec3& normal, std::vector<Lock>& locks);

// The phases of one leg, in frame order.
std::vector<ContactPhase> contact_phases(const LegMotion& leg);

// The locks inside a phase, ordered by their first frame.
std::vector<Lock> phase_locks(const LegMotion& leg, const ContactPhase& phase);

// The swing before a contact releases at most as much of the last contact's displacement along
// the ground (contact_pos against the input ankle on its last frame) as the input ankle travels
// in it; the rest is carried into this contact, which comes down that much nearer to where the
// last one held the foot, and a later swing makes it up. A foot that shuffles after a turn on
// the spot would otherwise pop by the whole displacement in a two-frame lift.
Vec3 carried_displacement(const LegMotion& leg, const ContactPhase& before, const ContactPhase& phase,
                          const std::vector<Vec3>& contact_pos);

// 0 < weight <= ~1 of lock l on frame f: it fades in after its touch-down and out before its lift
// over `blend` frames, so the foot rolls heel -> ball -> toe without jumps.
float lock_weight(const Lock& l, int f, int blend);

}  // namespace rigless
