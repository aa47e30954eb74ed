#include "polar_decompose.h"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace rigless::preroll {

void polar_decompose(const Eigen::Matrix3d& A, Eigen::Matrix3d& R, Eigen::Matrix3d& S) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  Eigen::Vector3d s = svd.singularValues();  // descending: column 2 is the smallest
  if ((U * V.transpose()).determinant() < 0) {
    U.col(2) = -U.col(2);
    s[2] = -s[2];
  }
  R = U * V.transpose();
  S = V * s.asDiagonal() * V.transpose();
}

}  // namespace rigless::preroll
