#include "poisson_interpolator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <queue>
#include <utility>

#include "deformation_gradients.h"
#include "polar_decompose.h"

namespace rigless::preroll {

namespace {

int find_root(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

// Faces sharing an undirected edge (every pair, so non-manifold edges link all their faces).
std::vector<std::vector<int>> edge_neighbours(const Faces& F) {
  std::vector<std::pair<uint64_t, int>> edges;
  edges.reserve(static_cast<size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = static_cast<uint32_t>(F(f, k)), b = static_cast<uint32_t>(F(f, (k + 1) % 3));
      edges.emplace_back(std::min(a, b) << 32 | std::max(a, b), static_cast<int>(f));
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::vector<int>> out(static_cast<size_t>(F.rows()));
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    for (size_t a = i; a < j; ++a)
      for (size_t b = i; b < j; ++b)
        if (a != b && edges[a].second != edges[b].second) out[edges[a].second].push_back(edges[b].second);
    i = j;
  }
  return out;
}

// Per component: true when each of its undirected edges is shared by exactly two faces.
std::vector<char> closed_components(const Faces& F, const std::vector<int>& component, int count) {
  std::vector<std::pair<uint64_t, int>> edges;
  edges.reserve(static_cast<size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = static_cast<uint32_t>(F(f, k)), b = static_cast<uint32_t>(F(f, (k + 1) % 3));
      edges.emplace_back(std::min(a, b) << 32 | std::max(a, b), component[F(f, k)]);
    }
  std::sort(edges.begin(), edges.end());
  std::vector<char> closed(static_cast<size_t>(count), 1);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i != 2) closed[edges[i].second] = 0;
    i = j;
  }
  return closed;
}

// Signed volume of each component of X (#V by 3), from the origin: for a closed component it does
// not depend on where the origin is.
Eigen::VectorXd component_volumes(const Vertices& X, const Faces& F, const std::vector<int>& component, int count) {
  Eigen::VectorXd vol = Eigen::VectorXd::Zero(count);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = X.row(F(f, 0)), b = X.row(F(f, 1)), c = X.row(F(f, 2));
    vol[component[F(f, 0)]] += a.dot(b.cross(c)) / 6.0;
  }
  return vol;
}

}  // namespace

Status PoissonInterpolator::validate() const {
  if (keys.size() < 2) return Status::error("Poisson interpolation needs at least two key shapes");
  if (key_times.size() != keys.size())
    return Status::error("Poisson interpolation: " + std::to_string(key_times.size()) + " key times for " +
                         std::to_string(keys.size()) + " keys");
  if (F.rows() == 0) return Status::error("Poisson interpolation: no triangles");
  for (size_t k = 0; k < keys.size(); ++k) {
    if (keys[k].rows() != keys[0].rows())
      return Status::error("Poisson interpolation: key " + std::to_string(k) + " has " +
                           std::to_string(keys[k].rows()) + " vertices, key 0 has " + std::to_string(keys[0].rows()));
    if (!keys[k].allFinite())
      return Status::error("Poisson interpolation: key " + std::to_string(k) + " is not finite");
    if (!std::isfinite(key_times[k]) || (k > 0 && !(key_times[k] > key_times[k - 1])))
      return Status::error("Poisson interpolation: key times must be finite and strictly increasing (key " +
                           std::to_string(k) + ")");
  }
  if (F.minCoeff() < 0 || F.maxCoeff() >= keys[0].rows())
    return Status::error("Poisson interpolation: a triangle index is out of range");
  return Status::success();
}

Status PoissonInterpolator::prepare() {
  prepared_ = factorised_ = false;
  if (Status s = validate(); !s) return s;
  const auto start = std::chrono::steady_clock::now();
  const Vertices& X0 = keys[0];
  const Eigen::Index nv = X0.rows(), nf = F.rows();

  // Components and pinned vertices: the first vertex of each component is pinned.
  std::vector<int> parent(static_cast<size_t>(nv));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(static_cast<size_t>(nv), 0);
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      used[F(f, k)] = 1;
      parent[find_root(parent, F(f, k))] = find_root(parent, F(f, (k + 1) % 3));
    }
  component_.assign(static_cast<size_t>(nv), -1);
  reduced_.assign(static_cast<size_t>(nv), -1);
  std::vector<int> root_component(static_cast<size_t>(nv), -1);
  component_count_ = 0;
  int n_reduced = 0;
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    int& c = root_component[find_root(parent, static_cast<int>(v))];
    if (c < 0) {
      c = component_count_++;  // first vertex of the component: pinned
    } else {
      reduced_[v] = n_reduced++;
    }
    component_[v] = c;
  }

  // Gradients of the hat functions on the reference, weighted by area: grad phi_a = n x (c - b) / 2A.
  corner_grad_.resize(static_cast<size_t>(nf));
  mass_.assign(n_reduced, 0.0);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(nf) * 9);
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Vector3d p[3] = {X0.row(F(f, 0)), X0.row(F(f, 1)), X0.row(F(f, 2))};
    const Eigen::Vector3d cr = (p[1] - p[0]).cross(p[2] - p[0]);
    const double two_area = cr.norm();
    const Eigen::Vector3d n = cr / two_area;
    Eigen::Matrix3d g;
    for (int c = 0; c < 3; ++c) g.col(c) = n.cross(p[(c + 2) % 3] - p[(c + 1) % 3]) / two_area;
    corner_grad_[f] = 0.5 * two_area * g;
    for (int c = 0; c < 3; ++c)
      if (reduced_[F(f, c)] >= 0) mass_[reduced_[F(f, c)]] += two_area / 6.0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const int ra = reduced_[F(f, a)], rb = reduced_[F(f, b)];
        if (ra >= 0 && rb >= 0) triplets.emplace_back(ra, rb, corner_grad_[f].col(a).dot(g.col(b)));
      }
  }
  Eigen::SparseMatrix<double> L(n_reduced, n_reduced);
  L.setFromTriplets(triplets.begin(), triplets.end());
  if (n_reduced > 0) {
    solver_.compute(L);
    if (solver_.info() != Eigen::Success)
      return Status::error("Poisson interpolation: the Laplacian of the neutral could not be factorised");
  }
  factor_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  face_neighbours_ = edge_neighbours(F);
  component_closed_ = closed_components(F, component_, component_count_);
  factorised_ = true;
  return prepare_keys();
}

Status PoissonInterpolator::prepare_keys() {
  prepared_ = false;
  if (!factorised_) return Status::error("Poisson interpolation: prepare() first");
  if (Status s = validate(); !s) return s;
  const Vertices& X0 = keys[0];
  const Eigen::Index nv = X0.rows(), nf = F.rows();

  // Per key: per-face rotation and stretch relative to the reference; component centroids,
  // volumes and the positions of unused vertices.
  const size_t nk = keys.size();
  std::vector<std::vector<Eigen::Quaterniond>> q(nk, std::vector<Eigen::Quaterniond>(static_cast<size_t>(nf)));
  face_coordinates_.assign(nk, KeyRows(nf, kFaceCoordinates));
  key_centroids_.assign(nk, KeyRows::Zero(component_count_, 3));
  key_volumes_.assign(nk, KeyRows());
  unused_.clear();
  for (Eigen::Index v = 0; v < nv; ++v)
    if (component_[v] < 0) unused_.push_back(static_cast<int>(v));
  key_unused_.assign(nk, KeyRows(static_cast<Eigen::Index>(unused_.size()), 3));
  std::vector<double> count(static_cast<size_t>(component_count_), 0.0);
  for (Eigen::Index v = 0; v < nv; ++v)
    if (component_[v] >= 0) count[component_[v]] += 1.0;
  std::vector<Eigen::Matrix3d> D;
  for (size_t k = 0; k < nk; ++k) {
    deformation_gradients(X0, keys[k], F, D);
    for (Eigen::Index f = 0; f < nf; ++f) {
      Eigen::Matrix3d R, S;
      polar_decompose(D[f], R, S);
      q[k][f] = Eigen::Quaterniond(R).normalized();
      face_coordinates_[k].row(f).tail<6>() << S(0, 0), S(1, 1), S(2, 2), S(0, 1), S(0, 2), S(1, 2);
    }
    for (Eigen::Index v = 0; v < nv; ++v)
      if (component_[v] >= 0) key_centroids_[k].row(component_[v]) += keys[k].row(v) / count[component_[v]];
    key_volumes_[k] = component_volumes(keys[k], F, component_, component_count_);
    for (size_t i = 0; i < unused_.size(); ++i)
      key_unused_[k].row(static_cast<Eigen::Index>(i)) = keys[k].row(unused_[i]);
  }

  // Rotation vectors: key 0 is the reference (no rotation); each later key's vector is the
  // branch of its rotation nearest the earlier key's vector plus the segment's path, so a face
  // carried past pi by the path keeps its turn in the curve through the keys.
  segment_angles.assign(nk - 1, Eigen::VectorXd(nf));
  shortest_angles.assign(nk - 1, Eigen::VectorXd(nf));
  face_coordinates_[0].leftCols<3>().setZero();
  for (size_t s = 0; s + 1 < nk; ++s) {
    const std::vector<Eigen::Quaterniond> r = choose_paths(static_cast<int>(s), q[s], q[s + 1]);
    for (Eigen::Index f = 0; f < nf; ++f) {
      const Eigen::Vector3d from = face_coordinates_[s].row(f).head<3>().transpose();
      const double step_sin = r[f].vec().norm();  // the path: angle in [0, 2 pi) about r's axis
      const Eigen::Vector3d step =
          step_sin > 1e-300 ? Eigen::Vector3d(r[f].vec() / step_sin * segment_angles[s][f]) : Eigen::Vector3d::Zero();
      const Eigen::Vector3d guess = from + step;
      const Eigen::Vector3d v = q[s + 1][f].vec() * (q[s + 1][f].w() < 0 ? -1.0 : 1.0);
      const double sin_half = v.norm();
      const double angle = 2.0 * std::atan2(sin_half, std::abs(q[s + 1][f].w()));  // in [0, pi]
      const Eigen::Vector3d axis = sin_half > 1e-12       ? Eigen::Vector3d(v / sin_half)
                                   : guess.norm() > 1e-12 ? Eigen::Vector3d(guess.normalized())
                                                          : Eigen::Vector3d::UnitX();
      // axis * (angle + 2 pi n) for the whole n nearest the guess along the axis.
      const double turns = std::round((axis.dot(guess) - angle) / (2.0 * M_PI));
      face_coordinates_[s + 1].row(f).head<3>() = (axis * (angle + 2.0 * M_PI * turns)).transpose();
    }
  }
  monotone_tangents(key_times, face_coordinates_, face_tangents_);
  monotone_tangents(key_times, key_centroids_, centroid_tangents_);
  monotone_tangents(key_times, key_volumes_, volume_tangents_);
  monotone_tangents(key_times, key_unused_, unused_tangents_);
  prepared_ = true;
  return Status::success();
}

std::vector<Eigen::Quaterniond> PoissonInterpolator::choose_paths(int segment,
                                                                  const std::vector<Eigen::Quaterniond>& q_from,
                                                                  const std::vector<Eigen::Quaterniond>& q_to) {
  const size_t nf = static_cast<size_t>(F.rows());
  std::vector<Eigen::Quaterniond> r(nf);
  for (size_t f = 0; f < nf; ++f) {
    r[f] = (q_to[f] * q_from[f].conjugate()).normalized();
    if (r[f].w() < 0) r[f].coeffs() = -r[f].coeffs();  // shortest arc
    shortest_angles[segment][f] = 2.0 * std::acos(std::min(1.0, r[f].w()));
  }
  if (path == RotationPath::consistent) {
    // Grow sign-consistent regions, deciding the least ambiguous faces (|w| near 1, small or
    // near-2pi turns) first, so each near-pi face takes the sign of its decided neighbours.
    std::vector<int> order(nf);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return r[a].w() > r[b].w(); });
    std::vector<char> decided(nf, 0);
    std::priority_queue<std::pair<double, std::pair<int, int>>> frontier;  // (|w|, (face, from))
    for (int seed : order) {
      if (decided[seed]) continue;
      frontier.push({1.0, {seed, -1}});
      while (!frontier.empty()) {
        const auto [f, from] = frontier.top().second;
        frontier.pop();
        if (decided[f]) continue;
        decided[f] = 1;
        if (from >= 0 && r[f].dot(r[from]) < 0) r[f].coeffs() = -r[f].coeffs();
        for (int nb : face_neighbours_[f])
          if (!decided[nb]) frontier.push({std::abs(r[nb].w()), {nb, f}});
      }
    }
  }
  for (size_t f = 0; f < nf; ++f) segment_angles[segment][f] = 2.0 * std::atan2(r[f].vec().norm(), r[f].w());
  return r;
}

void PoissonInterpolator::curve_rows(const HermiteWeights& w, const std::vector<KeyRows>& P,
                                     const std::vector<KeyRows>& M, KeyRows& out) {
  const int k = w.segment;
  out = w.v0 * P[k] + w.m0 * M[k] + w.v1 * P[k + 1] + w.m1 * M[k + 1];
}

// solver_.solve(rhs) with the C columns interleaved: P^T L^-T D^-1 L^-1 P rhs in one pass over
// the factor per triangular solve instead of one per column (the solve is memory-bound).
template <int C>
Eigen::Matrix<double, Eigen::Dynamic, C, Eigen::RowMajor> PoissonInterpolator::solve_rows(
    const Eigen::Matrix<double, Eigen::Dynamic, C, Eigen::RowMajor>& rhs) const {
  const Eigen::Index n = rhs.rows();
  if (n == 0) return rhs;
  Eigen::Matrix<double, Eigen::Dynamic, C, Eigen::RowMajor> x = solver_.permutationP() * rhs;
  const Eigen::SparseMatrix<double>& L = solver_.matrixL().nestedExpression();  // unit lower, by column
  const Eigen::VectorXd& D = solver_.vectorD();
  const int* outer = L.outerIndexPtr();
  const int* inner = L.innerIndexPtr();
  const double* value = L.valuePtr();
  double* X = x.data();
  for (Eigen::Index j = 0; j < n; ++j) {
    double xj[C];
    for (int c = 0; c < C; ++c) xj[c] = X[C * j + c];
    for (int k = outer[j]; k < outer[j + 1]; ++k) {
      const int i = inner[k];
      if (i <= j) continue;  // the stored unit diagonal, if any
      for (int c = 0; c < C; ++c) X[C * i + c] -= value[k] * xj[c];
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) x.row(j) /= D[j];
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    double xj[C];
    for (int c = 0; c < C; ++c) xj[c] = X[C * j + c];
    for (int k = outer[j]; k < outer[j + 1]; ++k) {
      const int i = inner[k];
      if (i <= j) continue;
      for (int c = 0; c < C; ++c) xj[c] -= value[k] * X[C * i + c];
    }
    for (int c = 0; c < C; ++c) X[C * j + c] = xj[c];
  }
  return solver_.permutationPinv() * x;
}

// The least area-weighted displacement that gives each closed component c its goal volume: x = x0 + lambda_c y on c with y = M^-1 g (M the lumped
// vertex areas of the reference, g the volume gradient: an even offset along the normals), and
// lambda_c making the volume, linearised at x0, meet its goal: lambda_c = (goal - V_c(x0)) /
// (g(x0)^T y)_c. g in y is taken from the interpolated faces (no second solve); L^-1 g (the
// energy-cheapest direction) measured the same on the tube at 1.6x the time per frame.
void PoissonInterpolator::keep_volumes(const Eigen::VectorXd& goal, Eigen::Ref<RowsX3> x0, const RowsX3& y) const {
  auto at = [&](int v) -> Eigen::Vector3d {  // pinned vertices sit at the origin in the solve
    return reduced_[v] >= 0 ? Eigen::Vector3d(x0.row(reduced_[v])) : Eigen::Vector3d::Zero();
  };
  Eigen::VectorXd volume = Eigen::VectorXd::Zero(component_count_), gy = Eigen::VectorXd::Zero(component_count_);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int c = component_[F(f, 0)];
    if (!component_closed_[c]) continue;
    const Eigen::Vector3d p[3] = {at(F(f, 0)), at(F(f, 1)), at(F(f, 2))};
    volume[c] += p[0].dot(p[1].cross(p[2])) / 6.0;
    for (int a = 0; a < 3; ++a)
      if (const int i = reduced_[F(f, a)]; i >= 0) gy[c] += p[(a + 1) % 3].cross(p[(a + 2) % 3]).dot(y.row(i)) / 6.0;
  }
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(component_count_);
  for (int c = 0; c < component_count_; ++c) {
    if (component_closed_[c] && gy[c] > 0) lambda[c] = (goal[c] - volume[c]) / gy[c];
  }
  for (size_t v = 0; v < reduced_.size(); ++v)
    if (const int i = reduced_[v]; i >= 0) x0.row(i) += lambda[component_[v]] * y.row(i);
}

void PoissonInterpolator::curve_deformations(const HermiteWeights& w, bool rotate,
                                             std::vector<Eigen::Matrix3d>& D) const {
  const Eigen::Index nf = F.rows();
  const int k = w.segment;
  const KeyRows &P0 = face_coordinates_[k], &P1 = face_coordinates_[k + 1];
  const KeyRows &M0 = face_tangents_[k], &M1 = face_tangents_[k + 1];
  D.resize(static_cast<size_t>(nf));
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Matrix<double, 1, kFaceCoordinates> c =
        w.v0 * P0.row(f) + w.m0 * M0.row(f) + w.v1 * P1.row(f) + w.m1 * M1.row(f);
    Eigen::Matrix3d S;
    S << c[3], c[6], c[7], c[6], c[4], c[8], c[7], c[8], c[5];
    const Eigen::Vector3d omega = c.head<3>().transpose();
    const double angle = omega.norm();
    D[f] = rotate && angle > 1e-300 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix() * S : S;
  }
}

void PoissonInterpolator::evaluate(double u, Vertices& X) const {
  const HermiteWeights w = hermite_weights(key_times, u);
  std::vector<Eigen::Matrix3d> D;
  curve_deformations(w, true, D);
  integrate(w, D, X);
}

void PoissonInterpolator::fit_rigid(double u, int iterations, Vertices& X) const {
  const HermiteWeights w = hermite_weights(key_times, u);
  std::vector<Eigen::Matrix3d> S, D, current;
  curve_deformations(w, false, S);
  D.resize(S.size());
  for (int it = 0; it < iterations; ++it) {
    deformation_gradients(keys[0], X, F, current);
    for (size_t f = 0; f < S.size(); ++f) {
      Eigen::Matrix3d R, unused;
      polar_decompose(current[f] * S[f], R, unused);  // the rotation nearest to D(X) S^-1, weighted by S
      D[f] = R * S[f];
    }
    integrate(w, D, X);
  }
}

void PoissonInterpolator::integrate(const HermiteWeights& w, const std::vector<Eigen::Matrix3d>& D, Vertices& X) const {
  const Eigen::Index nv = keys[0].rows(), nf = F.rows();
  // rhs: div of the deformations; normal (keep_volume): the volume gradient of the deformed faces,
  // sum over a vertex's faces of (D e1 x D e2) / 6.
  const bool volume =
      keep_volume && std::find(component_closed_.begin(), component_closed_.end(), 1) != component_closed_.end();
  RowsX3 rhs = RowsX3::Zero(solver_.rows(), 3), normal = RowsX3::Zero(volume ? solver_.rows() : 0, 3);
  const Vertices& X0 = keys[0];
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Matrix3d C = D[f] * corner_grad_[f];
    for (int j = 0; j < 3; ++j)
      if (const int i = reduced_[F(f, j)]; i >= 0) rhs.row(i) += C.col(j).transpose();
    if (!volume || !component_closed_[component_[F(f, 0)]]) continue;
    const Eigen::Vector3d e1 = X0.row(F(f, 1)) - X0.row(F(f, 0)), e2 = X0.row(F(f, 2)) - X0.row(F(f, 0));
    const Eigen::Vector3d g = (D[f] * e1).cross(D[f] * e2) / 6.0;
    for (int j = 0; j < 3; ++j)
      if (const int i = reduced_[F(f, j)]; i >= 0) normal.row(i) += g.transpose();
  }
  RowsX3 solved = solve_rows<3>(rhs);
  if (volume) {
    for (Eigen::Index i = 0; i < normal.rows(); ++i) normal.row(i) /= mass_[i];
    KeyRows goal;
    curve_rows(w, key_volumes_, volume_tangents_, goal);
    keep_volumes(Eigen::Map<const Eigen::VectorXd>(goal.data(), goal.size()), solved, normal);
  }

  X.resize(nv, 3);
  KeyRows mean = KeyRows::Zero(component_count_, 3);
  std::vector<double> count(static_cast<size_t>(component_count_), 0.0);
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (component_[v] < 0) continue;
    X.row(v) = reduced_[v] >= 0 ? Eigen::RowVector3d(solved.row(reduced_[v])) : Eigen::RowVector3d::Zero();
    mean.row(component_[v]) += X.row(v);
    count[component_[v]] += 1.0;
  }
  KeyRows goal;
  curve_rows(w, key_centroids_, centroid_tangents_, goal);
  for (int c = 0; c < component_count_; ++c) mean.row(c) = goal.row(c) - mean.row(c) / count[c];
  for (Eigen::Index v = 0; v < nv; ++v)
    if (component_[v] >= 0) X.row(v) += mean.row(component_[v]);
  if (!unused_.empty()) {
    curve_rows(w, key_unused_, unused_tangents_, goal);
    for (size_t i = 0; i < unused_.size(); ++i) X.row(unused_[i]) = goal.row(static_cast<Eigen::Index>(i));
  }
}

}  // namespace rigless::preroll
