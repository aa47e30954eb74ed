#include "deformation_gradients.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

namespace rigless::preroll {

namespace {
// [e1 e2 n] of triangle f of V; n is zero for a degenerate triangle (then D is singular, which
// polar_decompose handles).
Eigen::Matrix3d edge_frame(const Vertices& V, const Faces& F, Eigen::Index f) {
  const Eigen::Vector3d e1 = V.row(F(f, 1)) - V.row(F(f, 0)), e2 = V.row(F(f, 2)) - V.row(F(f, 0));
  const Eigen::Vector3d c = e1.cross(e2);
  const double len = c.norm();
  Eigen::Matrix3d W;
  W.col(0) = e1;
  W.col(1) = e2;
  W.col(2) = len > 0 ? Eigen::Vector3d(c / std::sqrt(len)) : Eigen::Vector3d::Zero();
  return W;
}
}  // namespace

void deformation_gradients(const Vertices& V0, const Vertices& V1, const Faces& F, std::vector<Eigen::Matrix3d>& D) {
  D.resize(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) D[f] = edge_frame(V1, F, f) * edge_frame(V0, F, f).inverse();
}

}  // namespace rigless::preroll
