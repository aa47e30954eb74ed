// Terrain adaptation and footstep cleanup (SAUCE D5.9 §4.1), the whole pipeline as one job:
//   1. ground (given)              5. ankle targets by phase
//   2. capture floor + T-pose      6. hip target (leg spheres)  7. stretch limits
//   3. root projection (spring)    8. counter-balancing, then FABRIK places the ankles
//   4. contacts per foot point     9. a new clip: same frames, fps and joints
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "../core/asset.h"
#include "../ground/ground.h"
#include "capture_floor.h"
#include "contacts.h"
#include "feet.h"
#include "metrics.h"
#include "params.h"

namespace rigless {

// What the clip shows before anything moves: stages 2 and 4 on the input.
struct TerrainAnalysis {
  FootMap feet;
  int first_frame = 0;                      // 1 when frame 0 is an added T-pose
  CaptureFloor floor;
  std::vector<int> point_leg, point_slot;   // #P every leg's points, flattened: feet.legs[leg].points[slot]
  std::vector<float> clearance;             // #P metres over the capture floor in contact
  std::vector<std::vector<uint8_t>> down;   // #P x #frames contacts (detected, then tags)

  int point_count() const { return static_cast<int>(point_leg.size()); }
  const FootPoint& point(int k) const { return feet.legs[point_leg[k]].points[point_slot[k]]; }
};

struct TerrainAdaptResult {
  TerrainAnalysis analysis;
  Clip clip;                              // adapted: same name, frames, fps and joints as the input
  Vec3 forward_velocity = Vec3::Zero();   // m/s added to the root (in-place cycles), model space
  std::vector<float> root_offset;         // #frames vertical root projection offset (m)
  std::vector<Vec3> hip_offset;           // #frames hip correction (reach + balance), model space
  std::vector<std::vector<Vec3>> ankle_target;  // #L x #frames ankle targets, model space
  std::vector<std::vector<int>> pivot;          // #L x #frames locked foot point of the leg, -1 = foot up
  TerrainMetrics metrics;
  float ms_analysis = 0, ms_targets = 0, ms_ik = 0;  // stage timings
  int ik_unconverged_frames =
      0;  // frames with an ankle still over ik_tolerance off its target after the two-bone finish
};

// Stages 2 and 4 alone on the clip as it is.
Status analyse_clip(const Skeleton& skeleton, const Clip& clip, const TerrainParams& params,
                    const std::vector<FootSpec>& feet, const std::vector<ContactTag>& tags, TerrainAnalysis& out);

// The analysis the adaptation makes (for contact views, reports and laying a preset along the
// walk): an in-place cycle walked forward first, as TerrainAdaptJob::run does, then analyse_clip.
// walked: the clip analysed; velocity: the travel added to its root (zero for a clip that walks).
Status analyse_walk(const Skeleton& skeleton, const Clip& clip, const TerrainParams& params,
                    const std::vector<FootSpec>& feet, const std::vector<ContactTag>& tags, Clip& walked,
                    Vec3& velocity, TerrainAnalysis& out);

struct TerrainAdaptJob {
  const Asset* input = nullptr;   // required: skeleton + clips, model space = world (used where it stands)
  int clip_index = 0;             // must name one of input->clips
  const Ground* ground = nullptr; // required, with triangles
  TerrainParams params;           // validated: ranges as in wasm/js/params/terrain.mjs
  std::vector<FootSpec> feet;     // empty = map from joint names
  std::vector<ContactTag> tags;   // manual contacts, point index as in TerrainAnalysis::points

  Status validate() const;
  Status run(TerrainAdaptResult& out) const;
};

}  // namespace rigless
