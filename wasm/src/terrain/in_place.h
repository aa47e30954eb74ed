// In-place cycles (CesiumMan, Fox): their supporting foot slides back under a root that stays
// put. Walking them forward at that speed makes the feet plant.
#pragma once
#include <vector>

#include "motion.h"

namespace rigless {

// tracks  #P foot point tracks; hip  #frames hip positions; leg_length metres.
// Returns the model-space velocity (m/s, horizontal) to add to the root so the lowest foot
// point stands still: minus the median horizontal velocity of the lowest point per frame; zero
// when the hips travel more than one leg length over the clip (not an in-place cycle).
Vec3 in_place_velocity(const std::vector<std::vector<Vec3>>& tracks, const std::vector<Vec3>& hip, int first, float fps,
                       float leg_length);

}  // namespace rigless
