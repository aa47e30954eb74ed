// Input checks shared by the pre-roll jobs: errors name the shape and the first offending
// element, so the CLI can print them as they are.
#pragma once
#include <string>

#include "../core/status.h"
#include "types.h"

namespace rigless::preroll {

// Relative area below which a triangle counts as degenerate: area < eps * diagonal^2.
constexpr double kDegenerateAreaEps = 1e-12;

// F  #F by 3 triangles into V  #V by 3 positions of the shape called `what`.
// Fails on an empty mesh, indices out of range, non-finite positions, and degenerate triangles
// (repeated index or area under kDegenerateAreaEps * bbox diagonal^2) — the deformation gradient of
// a degenerate neutral triangle is undefined.
Status check_triangle_mesh(const Vertices& V, const Faces& F, const std::string& what, bool allow_degenerate);

// Same vertex count and triangles as the neutral; other_F may be empty (it then shares
// neutral_F). Names the first differing triangle.
Status check_same_topology(const Vertices& neutral, const Faces& neutral_F, const Vertices& other, const Faces& other_F,
                           const std::string& other_what);

}  // namespace rigless::preroll
