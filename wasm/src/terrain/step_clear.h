// A foot put down across a step edge (§4.1.3: "the foot takes the ground's shape") is moved
// along its own length onto one tread.
#pragma once
#include <vector>

#include "contact_locks.h"

namespace rigless {

// The shift along the foot's length (at most 30 cm) that puts every down point of the phase
// first..last on one level, 3 cm clear of an edge, with no up point below the ground; zero when
// the foot already stands so or no move helps. `slope` turns the input foot onto the ground's
// slope, `carry` is the displacement the phase already carries.
Vec3 step_clear_shift(const LegMotion& leg, const std::vector<Lock>& locks, int first, int last, const Quat& slope,
                      const Vec3& carry, const Ground& ground, const CaptureFloor& floor,
                      const ProjectOptions& project);

}  // namespace rigless
