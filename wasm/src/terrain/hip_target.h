// Hip target (§4.1.4) with the leg stretch limits of §4.1.5: each leg reaches as far as a sphere
// of radius length * stretch_max about its ankle target; the hips move the least distance that
// puts every hip socket inside its sphere [Kovar et al. 2002], smoothed over time.
#pragma once
#include <vector>

#include "../core/transform.h"

namespace rigless {

// sockets  #L x #frames upper-leg joint positions (model, after the root projection);
// targets  #L x #frames ankle targets; radius  #L leg length; max_radius  #L leg length at
// full stretch (metres). out_offset  #frames translation of the hips: across, the per-frame
// least move into the `radius` spheres (alternating projections), spring-smoothed over
// halflife; in height, per frame the highest drop that puts every socket (moved across) inside
// its `radius` sphere, ramped in ahead of time and out after it by a look-ahead filter (running
// minimum, then three box averages over halflife * fps frames) that never lowers it less; then
// projected into the `max_radius` spheres where a leg still falls short.
void hip_offsets(const std::vector<std::vector<Vec3>>& sockets, const std::vector<std::vector<Vec3>>& targets,
                 const std::vector<float>& radius, const std::vector<float>& max_radius, float halflife, float fps,
                 std::vector<Vec3>& out_offset);

// The smallest-norm-ish d with |sockets_i + d - targets_i| <= radius_i for all i, starting from d.
Vec3 into_spheres(const std::vector<Vec3>& centres, const std::vector<float>& radius, Vec3 d);

}  // namespace rigless
