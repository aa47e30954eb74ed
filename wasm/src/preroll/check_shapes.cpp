#include "check_shapes.h"

#include <Eigen/Geometry>

#include "face_areas.h"

namespace rigless::preroll {

Status check_triangle_mesh(const Vertices& V, const Faces& F, const std::string& what, bool allow_degenerate) {
  if (V.rows() == 0 || F.rows() == 0) return Status::error(what + ": the mesh has no triangles");
  if (!V.allFinite()) {
    for (Eigen::Index v = 0; v < V.rows(); ++v)
      if (!V.row(v).allFinite()) return Status::error(what + ": vertex " + std::to_string(v) + " is not finite");
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= V.rows())
        return Status::error(what + ": triangle " + std::to_string(f) + " uses vertex " + std::to_string(F(f, k)) +
                             " of " + std::to_string(V.rows()));
  if (allow_degenerate) return Status::success();
  const double diag = bounding_box_diagonal(V);
  if (diag <= 0.0) return Status::error(what + ": all vertices coincide");
  Eigen::VectorXd A;
  face_areas(V, F, A);
  const double min_area = kDegenerateAreaEps * diag * diag;
  long count = 0, first = -1;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const bool repeated = F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2);
    if (repeated || !(A[f] > min_area)) {
      if (first < 0) first = static_cast<long>(f);
      ++count;
    }
  }
  if (count > 0)
    return Status::error(what + ": " + std::to_string(count) + " degenerate triangle" + (count > 1 ? "s" : "") +
                         " (zero area or repeated vertex), first is triangle " + std::to_string(first) +
                         "; remove or repair them before interpolating");
  return Status::success();
}

Status check_same_topology(const Vertices& neutral, const Faces& neutral_F, const Vertices& other, const Faces& other_F,
                           const std::string& other_what) {
  if (other.rows() != neutral.rows())
    return Status::error(other_what + " has " + std::to_string(other.rows()) + " vertices but the neutral has " +
                         std::to_string(neutral.rows()) + ": shapes must share one topology");
  if (other_F.rows() != 0) {
    if (other_F.rows() != neutral_F.rows())
      return Status::error(other_what + " has " + std::to_string(other_F.rows()) + " triangles but the neutral has " +
                           std::to_string(neutral_F.rows()) + ": shapes must share one topology");
    for (Eigen::Index f = 0; f < other_F.rows(); ++f)
      if (other_F.row(f) != neutral_F.row(f))
        return Status::error(other_what + ": triangle " + std::to_string(f) +
                             " differs from the neutral's: shapes must share one topology");
  }
  if (!other.allFinite()) {
    for (Eigen::Index v = 0; v < other.rows(); ++v)
      if (!other.row(v).allFinite())
        return Status::error(other_what + ": vertex " + std::to_string(v) + " is not finite");
  }
  return Status::success();
}

}  // namespace rigless::preroll
