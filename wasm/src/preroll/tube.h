// A generated pre-roll case: a closed tube (capped cylinder) along +Y, and its bent
// and twisted poses. Used by the tests, the benchmark and as the page's built-in pre-roll sample.
#pragma once
#include "types.h"

namespace rigless::preroll {

// radius, length  of the tube (base at y = 0); segments  around (>= 3), rings  along (>= 2).
// V  #V by 3, F  #F by 3 (outward, counter-clockwise): 2 * segments * (rings - 1) side triangles
// plus a fan of `segments` triangles on each cap; closed and manifold.
void make_tube(double radius, double length, int segments, int rings, Vertices& V, Faces& F);

// V  #V by 3 rest tube of the given length; bend_degrees about +Z around the axis point at 30% of
// the length, twist_degrees about the tube's own axis, both blended in with a smoothstep of the
// height between 30% and 70% (full beyond); out  #V by 3.
void bend_twist_tube(const Vertices& V, double length, double bend_degrees, double twist_degrees, Vertices& out);

}  // namespace rigless::preroll
