// The quality figures of an adapted clip, measured against its input.
#pragma once
#include <cstdint>
#include <vector>

#include "../ground/ground.h"
#include "capture_floor.h"
#include "feet.h"
#include "motion.h"

namespace rigless {

struct TerrainMetrics {
  float max_sink = 0.0f;           // m: worst dip of a foot point below its clearance over the new ground,
                                   // beyond its dip below its clearance over the capture floor
  float max_contact_error = 0.0f;  // m: worst |height over the ground - clearance| on frames it is down
  float max_drift = 0.0f;          // m: worst horizontal drift over an input stretch slower than
                                   // 0.15 m/s for more than 5 frames
  float root_accel_input = 0.0f;   // m/frame²: largest change of the hips' vertical velocity per frame
  float root_accel_output = 0.0f;
  float bone_scale_min = 1.0f;     // leg bone length over its input length, extremes over all frames
  float bone_scale_max = 1.0f;
  float min_knee_agreement = 1.0f; // min cosine between output and input knee bend axes (< 0: bent backwards)
  // Crouch: how far the hips sit below the lower of the root projection (the input's hip height
  // over its floor carried onto the ground) and the height at which every output leg reaches
  // its output ankle with the input's socket-ankle distance at that frame; 0 where they sit higher.
  float crouch_median = 0.0f;      // m
  float crouch_p95 = 0.0f;         // m
  float knee_flexion_input_median = 0.0f;   // degrees (0 = straight), over every leg and frame
  float knee_flexion_output_median = 0.0f;
  float knee_flexion_input_max = 0.0f;
  float knee_flexion_output_max = 0.0f;
};

struct MetricsInput {
  const ClipMotion* input = nullptr;   // required
  const ClipMotion* output = nullptr;  // required, same frames
  const FootMap* feet = nullptr;       // required
  const Ground* ground = nullptr;      // required
  CaptureFloor floor;
  std::vector<float> clearance;                // #points (legs' points, flattened)
  std::vector<std::vector<uint8_t>> down;      // #points x #frames
  int first = 0;                               // first analysed frame
  ProjectOptions project;
  std::vector<float> root_offset;              // #frames root projection (vertical, m)
};

TerrainMetrics terrain_metrics(const MetricsInput& in);

}  // namespace rigless
