// Signed volume enclosed by a triangle mesh (divergence theorem), and whether it is closed.
#pragma once
#include "types.h"

namespace rigless::preroll {

// V  #V by 3 vertex positions; F  #F by 3 counter-clockwise triangles.
// Sum of the signed tetrahedra (centroid, a, b, c): positive for an outward-oriented closed
// surface, independent of where it sits. For an open mesh it is the volume of the cone from the
// centroid, still a useful measure of collapse between frames of one topology.
double enclosed_volume(const Vertices& V, const Faces& F);

// True when every undirected edge of F is shared by exactly two triangles.
bool is_closed(const Faces& F);

}  // namespace rigless::preroll
