// Counter-balancing (the seed's future work, §4.1): the hips shift so that the whole-body centre
// of mass, from segment masses by Winter's anthropometric fractions, stays where the input had it
// over the feet: whatever the hip reach and the new ankle targets do to it is undone, and it
// leans along the walk by how much the ground the root follows rises over the half second about
// the frame (forward stepping up, back stepping down; on flat ground it holds). The height of the
// supporting feet over the root's ground, the rule before, averages out over a step (ahead of the
// hips at heel strike, behind at toe off): stairs down leant back 0.3 cm.
#pragma once
#include <vector>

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
  std::vector<float> root_offset;              // #frames
  float gain = 0.08f;     // m of lean per m the root's ground rises over the half second about a frame
  float halflife = 0.1f;  // s
  float fps = 30.0f;
};

// out_shift  #frames horizontal hip shift: the lean of the centre of mass (gain x the rise of
// root_offset from 0.25 s before to 0.25 s after, along the hips' heading) less what the hip and
// ankle moves already do to it, divided by the share of mass that follows the hips; spring-smoothed.
void balance_offsets(const BalanceInput& in, std::vector<Vec3>& out_shift);

}  // namespace rigless
