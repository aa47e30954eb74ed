// Per-face areas and the measures built on them.
#pragma once
#include <Eigen/Core>

#include "types.h"

namespace rigless::preroll {

// V  #V by 3 vertex positions; F  #F by 3 triangles; A  #F areas (output).
void face_areas(const Vertices& V, const Faces& F, Eigen::VectorXd& A);

// Length of the diagonal of the axis-aligned bounding box of V (0 for an empty V).
double bounding_box_diagonal(const Vertices& V);

}  // namespace rigless::preroll
