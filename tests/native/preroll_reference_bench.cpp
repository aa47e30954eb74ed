// Reference implementation of Poisson shape interpolation (Xu et al. 2006) for the pre-roll
// benchmark: preroll_reference_bench TRIANGLES [FRAMES]
// The paper's method written the straightforward way with Eigen's sparse matrices and none of the
// core's pre-roll code (only its tube generator and area measure, so input and error are the
// same): per face the deformation [e1' e2' n'] [e1 e2 n]^-1, polar decomposition by SVD, slerp of
// the rotation on its shortest arc and lerp of the stretch; per frame the target gradients
// W = G X_ref D^T, then L X = G^T M W with L = G^T M G (G the 3#F by #V gradient operator, M the
// face areas), one vertex pinned, and the centroid moved to the lerp of the keys' centroids. Two
// keys (neutral, target), linear timing, no alignment, no volume term. Prints {"triangles",
// "factor_s" (building G, L and factorising), "prepare_s" (also the decompositions),
// "frames_per_s", "area_p95", "endpoint_error" (frame N against the target over the bounding-box
// diagonal)} as JSON.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "preroll/area_deviation.h"
#include "preroll/face_areas.h"
#include "preroll/tube.h"

using namespace rigless::preroll;
using Clock = std::chrono::steady_clock;
using Sparse = Eigen::SparseMatrix<double>;

static double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: preroll_reference_bench TRIANGLES [FRAMES]\n");
    return 2;
  }
  const double wanted = std::stod(argv[1]);
  const int frames = argc > 2 ? std::stoi(argv[2]) : 20;
  const int segments = static_cast<int>(std::round(std::sqrt(wanted / 3.0)));  // as preroll_bench
  Vertices V0, V1;
  Faces F;
  make_tube(1.0, 10.0, segments, static_cast<int>(1.5 * segments), V0, F);
  bend_twist_tube(V0, 10.0, 120.0, 90.0, V1);
  const int nv = static_cast<int>(V0.rows()), nf = static_cast<int>(F.rows());

  const auto prepare_start = Clock::now();
  // Gradient operator of the reference: on face f, grad phi_i = n x e_i / (2 A), e_i the edge
  // opposite corner i (counter-clockwise), n the unit normal.
  std::vector<Eigen::Triplet<double>> g;
  Eigen::VectorXd area(nf);
  std::vector<Eigen::Quaterniond> rotation(nf);
  std::vector<Eigen::Matrix3d> stretch(nf);
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = V0.row(F(f, 0)), b = V0.row(F(f, 1)), c = V0.row(F(f, 2));
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    area[f] = 0.5 * cross.norm();
    const Eigen::Vector3d n = cross.normalized();
    const Eigen::Vector3d e[3] = {c - b, a - c, b - a};
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d grad = n.cross(e[i]) / (2.0 * area[f]);
      for (int d = 0; d < 3; ++d) g.emplace_back(3 * f + d, F(f, i), grad[d]);
    }
  }
  const auto factor_start = Clock::now();
  Sparse G(3 * nf, nv);
  G.setFromTriplets(g.begin(), g.end());
  Eigen::VectorXd mass(3 * nf);
  for (int f = 0; f < nf; ++f) mass.segment<3>(3 * f).setConstant(area[f]);
  const Sparse GtM = G.transpose() * mass.asDiagonal();
  const Sparse L = GtM * G;
  // Vertex 0 pinned: the free block of L is positive definite on a connected mesh.
  const Sparse Lfree = L.bottomRightCorner(nv - 1, nv - 1);
  Eigen::SimplicialLDLT<Sparse> solver(Lfree);
  if (solver.info() != Eigen::Success) {
    std::fprintf(stderr, "preroll_reference_bench: factorisation failed\n");
    return 2;
  }
  const double factor_s = seconds_since(factor_start);

  // Per face: T = [e1' e2' n'] [e1 e2 n]^-1 = R S (SVD polar, reflection folded into S).
  auto frame_of = [](const Vertices& V, const Faces& F, int f) {
    const Eigen::Vector3d e1 = V.row(F(f, 1)) - V.row(F(f, 0)), e2 = V.row(F(f, 2)) - V.row(F(f, 0));
    const Eigen::Vector3d n = e1.cross(e2);
    Eigen::Matrix3d m;
    m << e1, e2, n / std::sqrt(n.norm());
    return m;
  };
  for (int f = 0; f < nf; ++f) {
    const Eigen::Matrix3d T = frame_of(V1, F, f) * frame_of(V0, F, f).inverse();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(T, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d U = svd.matrixU();
    Eigen::Vector3d sigma = svd.singularValues();
    if ((U * svd.matrixV().transpose()).determinant() < 0) U.col(2) *= -1, sigma[2] *= -1;
    const Eigen::Matrix3d R = U * svd.matrixV().transpose();
    rotation[f] = Eigen::Quaterniond(R);
    if (rotation[f].w() < 0) rotation[f].coeffs() *= -1;  // the shortest arc from the identity
    stretch[f] = svd.matrixV() * sigma.asDiagonal() * svd.matrixV().transpose();
  }
  const Eigen::MatrixXd gradRef = G * V0;  // 3#F by 3: the tangent projection of each face
  const Eigen::RowVector3d centroid0 = V0.colwise().mean(), centroid1 = V1.colwise().mean();
  const double prepare_s = seconds_since(prepare_start);

  Eigen::VectorXd A0, A1, A, dev;
  face_areas(V0, F, A0);
  face_areas(V1, F, A1);
  std::vector<double> pooled;
  Vertices X(nv, 3);
  Eigen::MatrixXd W(3 * nf, 3);
  double eval_s = 0, endpoint_error = 0;
  for (int k = 0; k <= frames; ++k) {
    const double t = static_cast<double>(k) / frames;
    const auto start = Clock::now();
    for (int f = 0; f < nf; ++f) {
      const Eigen::Matrix3d S = (1 - t) * Eigen::Matrix3d::Identity() + t * stretch[f];
      const Eigen::Matrix3d D = Eigen::Quaterniond::Identity().slerp(t, rotation[f]).toRotationMatrix() * S;
      W.middleRows<3>(3 * f) = gradRef.middleRows<3>(3 * f) * D.transpose();
    }
    const Eigen::MatrixXd rhs = GtM * W;
    const Eigen::MatrixXd free = solver.solve(rhs.bottomRows(nv - 1));  // pinned vertex at 0
    X.row(0).setZero();
    X.bottomRows(nv - 1) = free;
    X.rowwise() += (1 - t) * centroid0 + t * centroid1 - X.colwise().mean();
    eval_s += seconds_since(start);
    if (k > 0 && k < frames) {
      face_areas(X, F, A);
      area_deviation(A0, A1, t, A, dev);
      pooled.insert(pooled.end(), dev.data(), dev.data() + dev.size());
    }
    if (k == frames) endpoint_error = (X - V1).rowwise().norm().maxCoeff() / bounding_box_diagonal(V1);
  }
  const double p95 =
      quantile(Eigen::Map<Eigen::VectorXd>(pooled.data(), static_cast<Eigen::Index>(pooled.size())), 0.95);
  std::printf(
      "{\"triangles\": %d, \"factor_s\": %.6f, \"prepare_s\": %.6f, \"frames_per_s\": %.3f, \"area_p95\": %.6f, "
      "\"endpoint_error\": %.3g}\n",
      nf, factor_s, prepare_s, (frames + 1) / eval_s, p95, endpoint_error);
  return 0;
}
