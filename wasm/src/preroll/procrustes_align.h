// Rigid (optionally uniformly scaled) alignment of one shape onto another of the same topology:
// the pre-transformation of section 5.3.4.1, which shrinks the per-face rotations the
// interpolation has to carry.
#pragma once
#include <Eigen/Geometry>

#include "types.h"

namespace rigless::preroll {

// Vsrc, Vdst  #V by 3 corresponding positions; F  #F by 3 triangles of Vsrc, whose areas weight
// the vertices (a third of each incident face), so dense regions do not dominate.
// allow_scale  also fit a uniform scale.
// T  (output) the similarity minimising sum_v w_v |T * Vsrc_v - Vdst_v|^2 (orthogonal
// Procrustes / Kabsch on the weighted covariance; det R = +1, never a reflection).
void procrustes_align(const Vertices& Vsrc, const Vertices& Vdst, const Faces& F, bool allow_scale, Eigen::Affine3d& T);

// V  #V by 3; out  #V by 3 (output, must not be V): T applied to every row.
void transform_vertices(const Eigen::Affine3d& T, const Vertices& V, Vertices& out);

}  // namespace rigless::preroll
