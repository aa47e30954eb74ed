// Automatic skin weights by bone-heat diffusion (Baran & Popovic 2007): for every bone j,
//   (L + H) w_j = H p_j,
// with L the cotangent Laplacian (area-weighted: M^-1 Lc), H diagonal with H_ii = 1 / d_i^2 for
// d_i the distance from vertex i to its nearest bone, and p_j(i) = 1 where bone j is that bone.
// Multiplied by the mass matrix the system is symmetric positive definite, factorised once and
// solved once per bone. "Nearest" is taken within the vertex's body part (torso, each arm, each
// leg), grown over the surface from the rings, so a hand hanging by the thigh does not claim it.
// Only the body (the largest shell) diffuses; vertices of the other shells copy the weights of
// their nearest body vertex (AutoRig::shell_nearest).
#pragma once
#include <array>
#include <vector>

#include "auto_rig.h"

namespace rigless::autorig {

struct SkinWeights {
  std::vector<std::array<uint16_t, 4>> joints;  // #V input vertices, up to 4 joints each
  std::vector<std::array<float, 4>> weights;    // #V, summing to 1
};

struct BoneHeatJob {
  const AutoRig* rig = nullptr;  // from SkeletonRestJob

  Status validate() const;
  Status run(SkinWeights& out) const;
};

}  // namespace rigless::autorig
