// Poisson shape interpolation (Xu et al. 2006; seed section 5.3.3) through a list of key shapes
// of one topology. Per triangle, the deformation from the reference key to every key is split
// into a rotation R and a symmetric stretch S (polar_decompose). R is written as a rotation
// vector on a branch that follows the chosen rotation path from key to key (so a face turning
// past pi keeps turning); those vectors and S are carried through all the keys by one C1 curve
// (key_curve: monotone cubic Hermite timed by the key parameters), so the motion has no jolt at
// an intermediate key; with two keys this is the slerp of R and the lerp of S. The interpolated
// deformations D_t are then integrated into vertex positions by the Poisson equation
// L x = div(D_t grad x_ref),  with L = G^T M G the cotangent Laplacian of the reference (G the
// per-face gradient, M the face areas). L depends only on the reference, so it is factorised once
// and every frame is three back-substitutions.
//
// Null space: each connected component is pinned at one vertex for the solve and then shifted
// so its centroid (vertex mean) follows the same curve through the keys' centroids; at a key the
// solution therefore equals the key exactly (up to round-off). Vertices that no triangle uses
// follow the curve through their key positions.
//
// Volume (keep_volume): after the Poisson solve each closed component is offset along its
// normals by the least area-weighted displacement that gives it the volume of the curve through
// the keys' volumes (one multiplier per component, the volume linearised at the Poisson solution;
// no second solve). Without it the integrated shape swells where the interpolated stretches are
// incompatible: by 3.1% on the tube bent 120 degrees and twisted 90 degrees, whose sheared faces
// turn past pi on their true path (the shortest arcs send 33 of them the wrong way, which happens
// to offset the swelling: the paper's 1.8%). At a key the correction is zero.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <vector>

#include "../core/status.h"
#include "key_curve.h"
#include "types.h"

namespace rigless::preroll {

enum class RotationPath {
  shortest,    // each face takes its own shortest arc (the paper): adjacent faces whose rotation
               // is near pi may go opposite ways round (seed figure 5.14)
  consistent,  // quaternion signs agree across neighbouring faces, grown from the most certain
               // faces: a region whose rotation passes pi keeps going the same way
};

struct PoissonInterpolator {
  // --- inputs (set before prepare) ---
  Faces F;                         // #F by 3 triangles shared by every key
  std::vector<Vertices> keys;      // #K >= 2 shapes, #V by 3 each; keys[0] is the reference whose
                                   // triangles must not be degenerate (check_triangle_mesh)
  std::vector<double> key_times;   // #K strictly increasing; evaluate(key_times[k]) == keys[k]
  RotationPath path = RotationPath::consistent;
  bool keep_volume = true;         // closed components keep the linearly interpolated volume

  // Fails on fewer than two keys, sizes unlike keys[0], times not strictly increasing.
  Status validate() const;
  // Decomposes the deformations, chooses the rotation paths and factorises L (validates first).
  Status prepare();
  // After keys and key_times changed (keys[0], F and the options kept): decomposes them again
  // without factorising L again. Requires a successful prepare().
  Status prepare_keys();
  // u  parameter, clamped to [key_times.front(), key_times.back()]; X  #V by 3 (output).
  // Requires a successful prepare().
  void evaluate(double u, Vertices& X) const;

  // Local/global rigid fitting (as-rigid-as-possible with the curve's stretches at u): `iterations`
  // rounds of, per face, the rotation nearest to X's deformation of it (times the stretch), then
  // the Poisson solve of those deformations into X. Faces whose interpolated rotations disagree
  // (near pi, long ways round) are brought back into one surface. X  #V by 3 (in and out).
  void fit_rigid(double u, int iterations, Vertices& X) const;

  // --- after prepare ---
  bool prepared() const { return prepared_; }
  double factor_seconds = 0.0;  // building and factorising L
  // Per segment k (keys k to k+1), per face: the rotation angle of the path taken, radians in
  // [0, 2 pi); above pi only where path == consistent carried a face the long way round.
  std::vector<Eigen::VectorXd> segment_angles;
  // Per segment, per face: the shortest-arc angle in [0, pi] (what the paper interpolates).
  std::vector<Eigen::VectorXd> shortest_angles;

 private:
  // Per face: rotation vector (3) and the stretch's xx, yy, zz, xy, xz, yz (6).
  static constexpr int kFaceCoordinates = 9;
  // The rotation of each face from key `segment` to the next along the chosen path (signs agree
  // across neighbours for RotationPath::consistent); fills the segment's angles.
  std::vector<Eigen::Quaterniond> choose_paths(int segment, const std::vector<Eigen::Quaterniond>& q_from,
                                               const std::vector<Eigen::Quaterniond>& q_to);
  using RowsX3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  template <int C>
  Eigen::Matrix<double, Eigen::Dynamic, C, Eigen::RowMajor> solve_rows(
      const Eigen::Matrix<double, Eigen::Dynamic, C, Eigen::RowMajor>& rhs) const;
  void keep_volumes(const Eigen::VectorXd& goal, Eigen::Ref<RowsX3> x0, const RowsX3& y) const;
  // Per face at w: the curve's deformation R S (rotate) or its stretch S alone.
  void curve_deformations(const HermiteWeights& w, bool rotate, std::vector<Eigen::Matrix3d>& D) const;
  // X from per-face deformations D: the Poisson solve, volume kept, centroids on the curve at w.
  void integrate(const HermiteWeights& w, const std::vector<Eigen::Matrix3d>& D, Vertices& X) const;
  // The curve through per-key rows at u: w . (P, M) over the segment's two keys.
  static void curve_rows(const HermiteWeights& w, const std::vector<KeyRows>& P, const std::vector<KeyRows>& M,
                         KeyRows& out);

  bool prepared_ = false;
  bool factorised_ = false;
  std::vector<KeyRows> face_coordinates_;                // #K of #F by 9: rotation vector and stretch
  std::vector<KeyRows> face_tangents_;                   // #K of #F by 9: their slopes d/du at the keys
  std::vector<Eigen::Matrix3d> corner_grad_;             // #F: columns A_f * grad phi of corners 0,1,2
  std::vector<double> mass_;                             // #reduced: lumped reference vertex areas
  std::vector<int> reduced_;                             // #V: index in the solve, -1 pinned/unused
  std::vector<int> component_;                           // #V: component id, -1 for unused vertices
  std::vector<int> unused_;                              // vertices no triangle uses
  int component_count_ = 0;
  std::vector<KeyRows> key_centroids_, centroid_tangents_;  // #K of #components by 3 vertex means
  std::vector<KeyRows> key_volumes_, volume_tangents_;      // #K of #components by 1 enclosed volumes
  std::vector<KeyRows> key_unused_, unused_tangents_;       // #K of #unused by 3 positions
  std::vector<char> component_closed_;                   // #components: every edge has two faces
  std::vector<std::vector<int>> face_neighbours_;        // #F: faces sharing an edge
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
};

}  // namespace rigless::preroll
