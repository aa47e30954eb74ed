// Reducing a vertex's skin influences to the four a Mesh keeps (glTF's JOINTS_0/WEIGHTS_0).
#pragma once
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace rigless {

// The four largest (weight, joint) influences of one vertex, normalised to sum 1; false when all
// weights are zero (joints and weights are then zeros). had_more: there were more than four.
bool strongest_four(std::vector<std::pair<float, int>>& influences, std::array<uint16_t, 4>& joints,
                    std::array<float, 4>& weights, bool& had_more);

}  // namespace rigless
