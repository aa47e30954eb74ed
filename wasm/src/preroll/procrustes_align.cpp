#include "procrustes_align.h"

#include <Eigen/SVD>

#include "face_areas.h"

namespace rigless::preroll {

void procrustes_align(const Vertices& Vsrc, const Vertices& Vdst, const Faces& F, bool allow_scale,
                      Eigen::Affine3d& T) {
  Eigen::VectorXd A;
  face_areas(Vsrc, F, A);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(Vsrc.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) w[F(f, k)] += A[f] / 3.0;
  const double total = w.sum();
  const Eigen::Vector3d cs = (Vsrc.transpose() * w) / total, cd = (Vdst.transpose() * w) / total;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  double src_var = 0.0;
  for (Eigen::Index v = 0; v < Vsrc.rows(); ++v) {
    const Eigen::Vector3d ps = Vsrc.row(v).transpose() - cs, pd = Vdst.row(v).transpose() - cd;
    H += w[v] * ps * pd.transpose();
    src_var += w[v] * ps.squaredNorm();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d d(1, 1, (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1);
  const Eigen::Matrix3d R = svd.matrixV() * d.asDiagonal() * svd.matrixU().transpose();
  const double s = allow_scale && src_var > 0 ? svd.singularValues().dot(d) / src_var : 1.0;
  T = Eigen::Affine3d::Identity();
  T.linear() = s * R;
  T.translation() = cd - s * R * cs;
}

void transform_vertices(const Eigen::Affine3d& T, const Vertices& V, Vertices& out) {
  // Out of place: clang 14's -O3 -msimd128 mis-vectorises the in-place row update (it read the
  // already-written z when computing x).
  const Eigen::Matrix3d M = T.linear();
  const Eigen::Vector3d t = T.translation();
  out.resize(V.rows(), 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    for (int k = 0; k < 3; ++k) out(v, k) = M(k, 0) * V(v, 0) + M(k, 1) * V(v, 1) + M(k, 2) * V(v, 2) + t[k];
}

}  // namespace rigless::preroll
