#include "face_areas.h"

#include <Eigen/Geometry>

namespace rigless::preroll {

void face_areas(const Vertices& V, const Faces& F, Eigen::VectorXd& A) {
  A.resize(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    A[f] = 0.5 * (b - a).cross(c - a).norm();
  }
}

double bounding_box_diagonal(const Vertices& V) {
  if (V.rows() == 0) return 0.0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

}  // namespace rigless::preroll
