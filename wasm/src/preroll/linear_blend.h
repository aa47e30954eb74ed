// The baseline: linear vertex blending (blendshape) through the same keys at the same
// parameters as the Poisson interpolation.
#pragma once
#include <vector>

#include "types.h"

namespace rigless::preroll {

// keys  #K shapes #V by 3; key_times  #K strictly increasing; u  clamped to their range;
// X  #V by 3 (output), piecewise linear between the two keys around u.
void linear_blend(const std::vector<Vertices>& keys, const std::vector<double>& key_times, double u, Vertices& X);

// Index k of the segment key_times[k]..key_times[k+1] holding u, and t in [0, 1] within it.
int key_segment(const std::vector<double>& key_times, double u, double& t);

}  // namespace rigless::preroll
