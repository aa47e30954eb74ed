// Poisson shape interpolation (Xu et al. 2006; seed section 5.3.3) through a list of key shapes
// of one topology. Per triangle, the deformation from the reference key to every key is split
// into a rotation R and a symmetric stretch S (polar_decompose); between two keys R follows a
// slerp and S a lerp; the interpolated deformations D_t are then integrated into vertex
// positions by the Poisson equation  L x = div(D_t grad x_ref),  with L = G^T M G the cotangent
// Laplacian of the reference (G the per-face gradient, M the face areas). L depends only on the
// reference, so it is factorised once and every frame is three back-substitutions.
//
// Null space: each connected component is pinned at one vertex for the solve and then shifted
// so its centroid (vertex mean) follows the linear interpolation of the keys' centroids; at a
// key the solution therefore equals the key exactly (up to round-off). Vertices that no triangle
// uses are blended linearly.
//
// Volume (keep_volume): after the Poisson solve each closed component is offset along its
// normals by the least area-weighted displacement that gives it the linear interpolation of the
// keys' volumes (one multiplier per component, the volume linearised at the Poisson solution; no
// second solve). Without it the integrated shape swells where the interpolated stretches are
// incompatible: by 3.1% on the tube bent 120 degrees and twisted 90 degrees, whose sheared faces
// turn past pi on their true path (the shortest arcs send 33 of them the wrong way, which happens
// to offset the swelling: the paper's 1.8%). At a key the correction is zero.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <vector>

#include "../core/status.h"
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
  // u  parameter, clamped to [key_times.front(), key_times.back()]; X  #V by 3 (output).
  // Requires a successful prepare().
  void evaluate(double u, Vertices& X) const;

  // --- after prepare ---
  bool prepared() const { return prepared_; }
  double factor_seconds = 0.0;  // building and factorising L
  // Per segment k (keys k to k+1), per face: the rotation angle of the path taken, radians in
  // [0, 2 pi); above pi only where path == consistent carried a face the long way round.
  std::vector<Eigen::VectorXd> segment_angles;
  // Per segment, per face: the shortest-arc angle in [0, pi] (what the paper interpolates).
  std::vector<Eigen::VectorXd> shortest_angles;

 private:
  struct FaceKey {      // one face in one key, relative to the reference
    Eigen::Quaterniond q;
    Eigen::Matrix3d S;
  };
  struct FaceSegment {  // the rotation from key k to k+1 of one face: r = q_{k+1} q_k^-1
    Eigen::Vector3d axis;
    double half_angle;  // in [0, pi]; the path of r^t is angle 2 * half_angle * t
  };
  void choose_paths(int segment);
  using RowsX3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  template <int C>
  Eigen::Matrix<double, Eigen::Dynamic, C, Eigen::RowMajor> solve_rows(
      const Eigen::Matrix<double, Eigen::Dynamic, C, Eigen::RowMajor>& rhs) const;
  void keep_volumes(int segment, double t, Eigen::Ref<RowsX3> x0, const RowsX3& y) const;

  bool prepared_ = false;
  std::vector<std::vector<FaceKey>> face_keys_;          // #K x #F
  std::vector<std::vector<FaceSegment>> face_segments_;  // (#K-1) x #F
  std::vector<Eigen::Matrix3d> corner_grad_;             // #F: columns A_f * grad phi of corners 0,1,2
  std::vector<double> mass_;                             // #reduced: lumped reference vertex areas
  std::vector<int> reduced_;                             // #V: index in the solve, -1 pinned/unused
  std::vector<int> component_;                           // #V: component id, -1 for unused vertices
  int component_count_ = 0;
  std::vector<Eigen::MatrixX3d> key_centroids_;          // #K: #components by 3 vertex means
  std::vector<Eigen::VectorXd> key_volumes_;             // #K: #components enclosed volumes
  std::vector<char> component_closed_;                   // #components: every edge has two faces
  std::vector<std::vector<int>> face_neighbours_;        // #F: faces sharing an edge
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
};

}  // namespace rigless::preroll
