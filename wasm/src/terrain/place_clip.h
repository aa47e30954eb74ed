// Puts a clip somewhere in a scene (one agent of a crowd): its start moved to a ground position,
// its walk turned to a heading about +Y, its motion started some frames late.
#pragma once
#include <vector>

#include "../core/asset.h"

namespace rigless {

struct PlaceClipReport {
  Vec3 start_input = Vec3::Zero();  // the hip (feet.hip) at the first analysed frame, input model space
  float heading_input = 0.0f;       // degrees: the input's walking direction (see PlaceClipJob)
  int first_frame = 0;              // 1 when frame 0 is an added T-pose
  bool in_place = false;            // the direction came from the feet of an in-place cycle
};

// A clip moved so that the ground projection (x, z) of its hip at the first analysed frame is
// `position`, and its walking direction is `heading_degrees` about +Y (0 = +Z, 90 = +X). The
// walking direction is the hip's horizontal travel from the first analysed to the last frame;
// an in-place cycle (travel under 0.2 m) walks the way its supporting foot slides back from,
// and one with no such motion faces +Z. Only the root joints' channels change (rotated about
// the start, then moved), so the pose and height are kept: the terrain stages place it on a
// ground afterwards.
// Time: the motion starts `offset` frames late; meanwhile the agent holds its first analysed
// pose (an added T-pose frame stays at frame 0). Output frame f + offset is input frame f for
// every f >= first_frame. `frames` sets the output length (-1 = input frames + offset): a
// shorter one cuts the end, a longer one holds the last pose. Same fps, joints and names.
struct PlaceClipJob {
  const Asset* input = nullptr;  // required
  int clip_index = 0;
  float x = 0.0f, z = 0.0f;      // metres, world
  float heading_degrees = 0.0f;
  int offset = 0;                // frames, >= 0
  int frames = -1;               // output frames, -1 = input frames + offset; else >= 3

  Status validate() const;
  // out: the placed clip (same name); report: what the input's start and heading were.
  Status run(Clip& out, PlaceClipReport& report) const;
};

}  // namespace rigless
