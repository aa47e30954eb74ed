// Hip target (§4.1.4) with the leg stretch limits of §4.1.5: the hips follow the root
// projection and drop only where a leg cannot reach its ankle target [Kovar et al. 2002],
// smoothly and within an acceleration budget; a leg may then stretch up to its limit.
#pragma once
#include <vector>

#include "../core/transform.h"

namespace rigless {

struct HipReach {
  std::vector<std::vector<Vec3>> sockets;   // #L x #frames upper-leg joints (model, after the root projection)
  std::vector<std::vector<Vec3>> targets;   // #L x #frames ankle targets
  std::vector<std::vector<float>> bent;  // #L x #frames socket-ankle distance a leg may reach before the hips drop
  std::vector<float> radius;  // #L leg length (straight)
  std::vector<float> max_radius;  // #L leg length at full stretch
  float halflife = 0.1f;  // s: smoothing across; time constant of the drop
  float fps = 30.0f;
  float max_accel = 1e30f;  // m/frame^2 the drop may accelerate by (it stiffens to stay within)
};

// #frames translation of the hips. Across: per frame the least move of the sockets into the
// straight legs' spheres, spring-smoothed over halflife. In height: per frame the highest drop
// that puts every socket (moved across) within `bent` of its ankle target is a ceiling; the
// drop is the curve closest to no drop that never rises over a ceiling and bends over about
// halflife (smooth_below), stiffened until its vertical acceleration is within max_accel.
// Last, sockets still out of the stretched legs' reach are projected into it.
void hip_offsets(const HipReach& in, std::vector<Vec3>& out_offset);

// The smallest-norm-ish d with |d - centres_i| <= radius_i for all i, starting from d.
Vec3 into_spheres(const std::vector<Vec3>& centres, const std::vector<float>& radius, Vec3 d);

}  // namespace rigless
