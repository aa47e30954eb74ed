// Polygon triangulation for OBJ faces.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "../core/transform.h"

namespace rigless {

// positions: #V; polygon: n >= 3 indices into positions, in winding order; out: n-2 triangles
// appended, same winding. Triangles and quads are fanned from their first vertex whatever their
// shape, so shapes of one topology (a base mesh and its morphs, where a deformed quad may turn
// non-convex) triangulate alike. Larger polygons are fanned when convex in their best-fit plane
// and ear-clipped when clearly not. Returns the kind of polygon for the importer's notes.
enum class PolygonKind { kConvex, kNonConvexQuad, kEarClipped };
PolygonKind triangulate_polygon(const std::vector<Vec3>& positions, const std::vector<uint32_t>& polygon,
                                std::vector<std::array<uint32_t, 3>>& out);

}  // namespace rigless
