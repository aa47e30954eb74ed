// Triangles of one mesh that cross each other: an in-between frame whose body passes through
// itself breaks the cloth and hair simulations a pre-roll exists for.
#pragma once
#include <cstdint>
#include <vector>

#include "types.h"

namespace rigless::preroll {

// Vertex ids that merge vertices at the same position (within `tolerance`, metres) of V (#V by 3):
// weld[v] is the smallest index at v's position. Triangles sharing a welded vertex touch by
// construction (a seam of duplicated vertices, a fan), so they are never reported as crossing.
std::vector<int> weld_ids(const Vertices& V, double tolerance);

// V  #V by 3, F  #F by 3, weld  #V (weld_ids of the rest shape, or the identity).
// pairs  (output) sorted keys a << 32 | b (a < b face indices) of every pair of triangles that
// share no welded vertex and intersect (an edge of one pierces the other). Broad phase: a
// uniform grid of cell about twice the mean edge length over the triangles' bounding boxes.
void intersecting_pairs(const Vertices& V, const Faces& F, const std::vector<int>& weld, std::vector<uint64_t>& pairs);

}  // namespace rigless::preroll
