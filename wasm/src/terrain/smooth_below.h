// The smooth curve closest to a target that never rises over a ceiling: the hips' height drop
// (§4.1.4) is solved per clip, as the clip is baked and its future known.
#pragma once
#include <vector>

namespace rigless {

// Minimises  sum_f (y_f - target_f)^2 + stiffness * sum_f (y_{f+1} - 2 y_f + y_{f-1})^2
// subject to y_f <= ceiling_f for every f: a banded least-squares problem with inequality
// constraints, solved by an active set (each round one pentadiagonal solve). The stiffness is
// (time constant in frames)^4, so the curve bends over about that many frames. Every returned
// y_f is <= ceiling_f; inputs of different sizes give an empty result.
std::vector<float> smooth_below(const std::vector<float>& target, const std::vector<float>& ceiling, double stiffness);

}  // namespace rigless
