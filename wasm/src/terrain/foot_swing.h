// Ankle targets while the foot is up (§4.1.3 foot up, into and out of foot down), after the
// contacts (ankle_targets.h): the blends of each contact's displacement into the swings either
// side, and the clearance that keeps every foot point over its floor.
#pragma once
#include <vector>

#include "contact_locks.h"

namespace rigless {

// Foot up and the blends: every frame outside the phases gets the input ankle plus a fading
// share of the displacement (contact_pos/rot against the input) of the contacts either side.
void blend_swings(const LegMotion& leg, const std::vector<ContactPhase>& phases, const std::vector<Vec3>& contact_pos,
                  const std::vector<Quat>& contact_rot, const AnkleTargetOptions& options, AnkleTargets& out);

// A planted foot whose lifted points would go below their floor turns up onto its locked point;
// then the ankle is lifted where a point is still below it (out.pivot says which frames are planted).
void keep_clear(const LegMotion& leg, const Ground& ground, const CaptureFloor& floor,
                const AnkleTargetOptions& options, AnkleTargets& out);

}  // namespace rigless
