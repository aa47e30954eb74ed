// Mesh decimation by shortest-edge collapse, keeping a closed manifold closed: an edge is
// collapsed only if the link condition holds and no surviving triangle flips.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "../core/transform.h"

namespace rigless {

// V: #V x 3 positions, F: #F triangles of a closed edge-manifold mesh, both replaced by the
// decimated mesh (unused vertices dropped). target_triangles: stop at or below this count.
// place: where the merged vertex goes, given the edge's midpoint (e.g. onto an implicit surface).
void collapse_edges(std::vector<Vec3>& V, std::vector<std::array<uint32_t, 3>>& F, int target_triangles,
                    const std::function<Vec3(const Vec3&)>& place);

}  // namespace rigless
