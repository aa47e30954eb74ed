// The built-in mannequin mesh: the implicit body of body_parts.h polygonised into one closed,
// outward-oriented surface, with vertex normals and a 4-influence skin on the mannequin skeleton.
#pragma once
#include "../core/mesh.h"
#include "../core/skeleton.h"

namespace rigless {

// skeleton: made by mannequin_skeleton(). cell: polygonisation grid spacing in metres;
// target_triangles: the count the fine surface is decimated to. Inverse binds are the inverses
// of the rest model matrices.
Mesh mannequin_mesh(const Skeleton& skeleton, float cell = 0.012f, int target_triangles = 12000);

}  // namespace rigless
