// Foot contacts (§4.1.2): a foot point is down when its speed and its height over the ground
// under it are both under thresholds [Pražák 2012]; a median filter removes flicker, and manual
// tags add or remove ranges after detection, so they win.
#pragma once
#include <cstdint>
#include <vector>

#include "../core/transform.h"

namespace rigless {

struct ContactOptions {
  float speed_threshold = 0.5f;   // m/s, central-difference speed
  float height_threshold = 0.05f; // metres above the point's own clearance
  int median_window = 5;          // frames, odd, >= 1 (1 = no filter)
  // metres above the clearance: the ends of a contact higher than this are not down (a point
  // still slow while it settles or lifts off), so "down" means on its clearance.
  float settle_height = 0.01f;
};

// A manual tag: point index (into the flattened list of foot points), inclusive frame range.
struct ContactTag {
  int point = 0;
  int first = 0, last = 0;
  bool down = true;  // true adds a contact, false removes one
};

struct ContactRange {
  int first = 0, last = 0;  // inclusive frames
};

// tracks  #P point tracks (#frames positions); heights  #P x #frames heights over the ground
// under each point minus its clearance. Frames before `first` are never down; a run is trimmed
// to its frames within settle_height, and dropped when even its lowest frame is above it.
// out_down  #P x #frames 0/1.
void detect_contacts(const std::vector<std::vector<Vec3>>& tracks, const std::vector<std::vector<float>>& heights,
                     int first, float fps, const ContactOptions& options, const std::vector<ContactTag>& tags,
                     std::vector<std::vector<uint8_t>>& out_down);

// Maximal runs of 1s.
std::vector<ContactRange> contact_ranges(const std::vector<uint8_t>& down);

}  // namespace rigless
