// Per-triangle affine deformation between two shapes of one topology (Sumner & Popovic 2004,
// as used by Xu et al. 2006): the 3x3 matrix D with D * [e1 e2 n0] = [e1' e2' n1], where e1, e2
// are two edges of the triangle and n = (e1 x e2) / sqrt|e1 x e2| a normal-based third vector
// whose length follows the edges, so a uniform scale of the triangle is a uniform scale of D.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "types.h"

namespace rigless::preroll {

// V0  #V by 3 reference positions (triangles must not be degenerate: check_triangle_mesh);
// V1  #V by 3 deformed positions (degenerate or flipped triangles allowed); F  #F by 3;
// D   #F 3x3 matrices (output), D[f] maps reference vectors of triangle f to deformed ones.
void deformation_gradients(const Vertices& V0, const Vertices& V1, const Faces& F, std::vector<Eigen::Matrix3d>& D);

}  // namespace rigless::preroll
