// The stages of TerrainAdaptJob::run (SAUCE D5.9 §4.1), each a function of the stages before:
//   in-place walk -> analysis (capture floor, contacts) -> root projection -> ankle targets
//   -> hip targets (reach, balance) -> leg IK -> toe bend -> metrics.
// All in metres, model space = world.
#pragma once
#include <cstdint>
#include <vector>

#include "adapt.h"
#include "ankle_targets.h"

namespace rigless {

ProjectOptions project_options(const TerrainParams& params);

// An in-place cycle walks forward so its feet plant instead of sliding back: at
// params.forward_speed, or (auto_forward) at the speed its supporting foot slides back. Adds
// the travel to the root of `clip` and returns the velocity (zero when nothing was added).
Status walk_in_place_cycle(const Skeleton& sk, const std::vector<FootSpec>& feet, const TerrainParams& params,
                           Clip& clip, Vec3& out_velocity);

struct LegTargets {
  std::vector<AnkleTargets> targets;               // #L
  std::vector<std::vector<Vec3>> ankle_input;      // #L x #frames input ankles after the root projection
  std::vector<std::vector<uint8_t>> slow;          // #points x #frames: inside a slow stretch of the input
};

// Ankle targets per leg by step phase (ankle_targets.h) from the input after the root projection.
void leg_targets(const Skeleton& sk, const TerrainAnalysis& an, const ClipMotion& motion,
                 const std::vector<float>& root_offset, const Ground& ground, const TerrainParams& params,
                 LegTargets& out);

struct HipTargets {
  std::vector<Vec3> offset;          // #frames hip move on top of the root projection (reach + balance)
  std::vector<Vec3> balance_shift;   // #frames the balance part of it
};

// The hips within every leg's reach of its ankle target (hip_target.h), then counter-balanced
// (balance.h) and brought within reach again from there. Keeps the hips' vertical acceleration
// within 1.5 times the input's plus 1 mm/frame^2 (half the input's and 1 mm/frame^2 are the
// drop's budget).
void hip_targets(const TerrainAnalysis& an, const ClipMotion& motion, const std::vector<float>& root_offset,
                 const LegTargets& legs, const TerrainParams& params, float fps, HipTargets& out);

// FABRIK places every ankle on its target with the hips moved; the rest of the body keeps the
// input pose. A leg FABRIK leaves short is finished by two-bone IK; unconverged counts the
// frames with an ankle still off its target by more than the IK tolerance.
Status solve_legs(const Skeleton& sk, const FootMap& fm, const ClipMotion& motion, const Clip& clip,
                  const std::vector<float>& root_offset, const LegTargets& legs, const HipTargets& hips,
                  const TerrainParams& params, Clip& out, int& unconverged);

// The toe tips on their own contact heights: the toes bend (the IK fitted heel and ball).
void bend_toes(const Skeleton& sk, const TerrainAnalysis& an, const LegTargets& legs, const Ground& ground,
               const TerrainParams& params, Clip& clip);

// The quality figures of the adapted clip against its input.
TerrainMetrics measure_adaptation(const Skeleton& sk, const TerrainAnalysis& an, const ClipMotion& input,
                                  const Clip& adapted, const Ground& ground, const TerrainParams& params,
                                  const std::vector<float>& root_offset);

}  // namespace rigless
