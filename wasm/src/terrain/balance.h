// Counter-balancing (the seed's future work, §4.1): the hips shift so that the whole-body centre
// of mass, from segment masses by Winter's anthropometric fractions, stays where the input had it
// over the feet: whatever the hip reach and the new ankle targets do to it is undone, and it
// leans along the walk by how much higher the supporting feet stand than the ground the root
// follows (forward stepping up, back stepping down). On flat ground or a uniform slope it holds.
#pragma once
#include <vector>

#include "../ground/ground.h"
#include "capture_floor.h"
#include "feet.h"

namespace rigless {

// Fractions of body mass and centre positions along each segment (proximal to distal), D. A.
// Winter, "Biomechanics and Motor Control of Human Movement", 4th ed., table 4.1. The rest of the
// body (head, arms, trunk: 0.678 for two legs) moves with the hips.
struct SegmentMasses {
  float thigh = 0.100f, thigh_centre = 0.433f;
  float shank = 0.0465f, shank_centre = 0.433f;
  float foot = 0.0145f;
};

// How far the centre of mass moves when the hips move by d_hip (the upper body with them) and
// each leg's ankle by d_ankle[l] (its knee by their mean): a linear map of the displacements.
Vec3 centre_of_mass_shift(const std::vector<Leg>& legs, const Vec3& d_hip, const std::vector<Vec3>& d_ankle,
                          const SegmentMasses& masses = {});

struct BalanceInput {
  const std::vector<Leg>* legs = nullptr;
  std::vector<Vec3> hip;                       // #frames input hip positions
  std::vector<Vec3> hip_shift;                 // #frames hip move before balance (root + reach)
  std::vector<std::vector<Vec3>> ankle_input;  // #L x #frames input ankles (after the root projection)
  std::vector<std::vector<Vec3>> ankle_target; // #L x #frames
  std::vector<std::vector<int>> pivot;         // #L x #frames locked point, -1 = foot up
  std::vector<float> root_offset;              // #frames
  CaptureFloor floor;
  const Ground* ground = nullptr;
  ProjectOptions project;
  float gain = 0.5f;      // m of lean per m of height between the support and the root's ground
  float halflife = 0.1f;  // s
  float fps = 30.0f;
};

// out_shift  #frames horizontal hip shift: the lean of the centre of mass less what the hip and
// ankle moves already do to it, divided by the share of mass that follows the hips; spring-smoothed.
void balance_offsets(const BalanceInput& in, std::vector<Vec3>& out_shift);

}  // namespace rigless
