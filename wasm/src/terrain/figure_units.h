// The adaptation's thresholds and quality figures are in metres for a figure that metres
// suit. A figure far from that size (a glTF that says metres but is in centimetres, like the
// Fox sample at 79 "m" tall) is adapted in metres: clip and ground are scaled by the power of
// ten that brings its mean rest leg length into [0.1, 2) m, and the result is scaled back.
#pragma once
#include "../core/clip.h"
#include "../core/skeleton.h"
#include "../ground/ground.h"
#include "feet.h"

namespace rigless {

// Metres per model unit of the figure whose legs `feet` maps: 1, or a power of ten.
float figure_metres_per_unit(const FootMap& feet);

// Multiplies every translation (rest and per frame) by s.
void scale_skeleton(Skeleton& skeleton, float s);
void scale_clip(Clip& clip, float s);

// The ground with every vertex multiplied by s (tree rebuilt).
void scale_ground(const Ground& ground, float s, Ground& out);

}  // namespace rigless
