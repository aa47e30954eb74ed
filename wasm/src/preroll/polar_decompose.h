// Polar decomposition A = R * S into a rotation and a symmetric stretch, robust to reflections
// and singular A (degenerate or flipped triangles).
#pragma once
#include <Eigen/Core>

namespace rigless::preroll {

// A  3x3; R  3x3 proper rotation (det +1) nearest to A; S  3x3 symmetric with R * S = A.
// From the SVD A = U diag(s) V^T: R = U V^T, S = V diag(s) V^T. When det(U V^T) < 0 (A reflects)
// the smallest singular direction is flipped in both, so R stays a rotation and S takes the
// reflection as one negative eigenvalue: the product is still exactly A.
void polar_decompose(const Eigen::Matrix3d& A, Eigen::Matrix3d& R, Eigen::Matrix3d& S);

}  // namespace rigless::preroll
