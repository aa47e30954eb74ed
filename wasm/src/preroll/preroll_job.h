// The pre-roll of seed section 5.3.4, step by step:
//   1. check the shapes (one topology, no degenerate neutral triangle, frames in order);
//   2. pre-transform: align the neutral to the target (Procrustes, section 5.3.4.1) or apply
//      the user's matrix; the sequence starts at the aligned neutral;
//   3. keys: aligned neutral at u = 0, the intermediate shapes at the parameters of their frames
//      (section 5.3.4.2), the target at u = 1; timing maps frames to u (hold, ease);
//   4. Poisson interpolation through the keys (factorised once), or the linear baseline;
//   5. diagnostics: faces whose rotation nears pi per segment, with a proposed intermediate shape,
//      which (auto_intermediates) the Poisson route then passes through;
//   6. with the shot's next frame: the last frames take on the shot's velocity (match_velocity).
// Measures, crossings and the linear baseline always refer to the given keys (neutral, via,
// target), never to a proposed shape.
#pragma once
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "../core/status.h"
#include "poisson_interpolator.h"
#include "preroll_timing.h"
#include "types.h"

namespace rigless::preroll {

enum class PrerollMethod { poisson, linear };
enum class AlignMode { none, rigid, similarity, matrix };

struct PrerollShape {
  std::string name;  // for messages ("via 'arm_up.obj'")
  Vertices V;        // #V by 3, same topology as the neutral
  int frame = 0;     // hold < frame < frames
};

// Faces whose rotation from one key to the next nears pi, where adjacent faces may take
// diverging paths (seed figure 5.14).
struct NearPiReport {
  int segment = 0;              // keys segment .. segment + 1
  int from_frame = 0, to_frame = 0;
  int near_pi_faces = 0;        // shortest-arc angle >= near_pi_degrees
  int long_way_faces = 0;       // faces the consistent path carries beyond pi
  double max_angle_degrees = 0.0;  // largest shortest-arc angle in the segment
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // mean of the flagged faces' centroids on the later key
  std::vector<int> faces;       // indices of the flagged faces (near pi or long way)
};

// Triangles of an in-between frame that cross each other and do not cross in the keys around it.
struct SelfIntersectionReport {
  int frame = 0;
  int pairs = 0;                // crossing triangle pairs new in this frame
  std::vector<int> faces;       // the triangles of those pairs, ascending
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // mean centroid of those faces in the frame
};

// A proposed intermediate shape: the sign-consistent Poisson frame of a segment's largest area
// deviation, fitted rigidly (PoissonInterpolator::fit_rigid), with that deviation before and after.
struct Proposal {
  int segment = 0;                 // of the given keys
  int frame = 0;
  double area_p95_before = 0.0;    // the frame's p95 relative area deviation, as interpolated
  double area_p95_after = 0.0;     // the proposal's (both against the given keys' areas)
  Vertices V;                      // #V by 3
};

struct FrameMeasures {
  int segment = 0;
  double t = 0.0;             // position within the segment
  double area_p95 = 0.0;      // 95th percentile of the per-face relative area deviation
  double area_max = 0.0;
  double area_total = 0.0;
  double volume = 0.0;
  double volume_deviation = 0.0;  // |volume - lerp of the keys' volumes| / |that lerp|
};

struct PrerollJob {
  // --- inputs ---
  Vertices neutral;                 // #V by 3, the character's neutral (rest) shape
  Faces F;                          // #F by 3, shared by every shape
  Vertices target;                  // #V by 3, the shot's first frame
  std::vector<PrerollShape> via;    // intermediate shapes, any order (sorted by frame)
  PrerollTiming timing;             // frames N, hold, ease
  AlignMode align = AlignMode::rigid;
  Eigen::Affine3d user_alignment = Eigen::Affine3d::Identity();  // model space, for AlignMode::matrix
  RotationPath path = RotationPath::consistent;
  bool keep_volume = true;          // closed components keep the interpolated volume (PoissonInterpolator)
  double near_pi_degrees = 165.0;   // rotation above which a face is reported
  // A segment with faces near pi (or carried past it) gets its proposal as an intermediate key.
  bool auto_intermediates = true;
  int fit_iterations = 12;          // rounds of rigid fitting of a proposal (each one Poisson solve)
  // The shot's frame after the target (#V by 3; empty: none). The pre-roll then meets the target
  // with the shot's per-vertex velocity (shot_next - target) * shot_step instead of a stop.
  Vertices shot_next;
  double shot_step = 1.0;           // pre-roll frames per shot frame (pre-roll fps / shot fps)
  int match_frames = 8;             // frames before the target over which the velocity is blended in

  Status validate() const;
  Status prepare();  // steps 1-5 up to the factorisation; frames are then evaluated on demand

  // --- after prepare ---
  Eigen::Affine3d alignment = Eigen::Affine3d::Identity();  // applied to the neutral
  std::vector<Vertices> keys;       // aligned neutral, via shapes by frame, target
  std::vector<int> key_frames;      // #K frame numbers (the neutral's is 0)
  std::vector<double> key_times;    // #K parameters
  PoissonInterpolator poisson;
  std::vector<NearPiReport> near_pi;  // one per segment of the given keys with flagged faces
  std::vector<Proposal> proposals;    // the intermediate keys auto_intermediates added
  const std::vector<int>& given_key_frames() const { return given_frames_; }  // key_frames without them
  bool closed = false;              // the neutral, its seams welded, is closed (volume is meaningful)
  int match_window = 0;             // frames of the velocity match (0: no shot_next)

  // f in 0..N; X  #V by 3 (output).
  void frame(int f, PrerollMethod method, Vertices& X) const;
  // Measures of X as frame f; dev  #F per-face relative area deviation (output, may be null).
  FrameMeasures measure(int f, const Vertices& X, Eigen::VectorXd* dev) const;
  // Crossing triangles of X as frame f that the keys around it do not have (false when none).
  // Triangles that share a vertex, or a vertex position in the neutral, never count.
  bool self_intersections(int f, const Vertices& X, SelfIntersectionReport& out) const;
  // A shape for segment `segment` of the given keys (Proposal): a starting point the user can
  // accept, move or edit; the one auto_intermediates added when there is one.
  Status propose_intermediate(int segment, Proposal& out) const;

 private:
  // The given keys (neutral, via, target): what measures and the linear baseline refer to.
  std::vector<Vertices> given_keys_;
  std::vector<double> given_times_;
  std::vector<int> given_frames_;
  std::vector<Eigen::VectorXd> key_areas_;       // of the given keys
  std::vector<double> key_volumes_;
  std::vector<int> weld_;                        // #V: vertex ids merged by position in every key
  Faces welded_F_;                               // #F by 3: F over weld_, what the solve sees
  std::vector<std::vector<uint64_t>> key_pairs_; // per given key: crossing pairs already in it
  Vertices match_poisson_, match_linear_;        // #V by 3: shot velocity minus the last step, per method

  void raw_frame(int f, PrerollMethod method, Vertices& X) const;
  // The proposal for given segment `segment` from the sign-consistent interpolator I of the given keys.
  Status make_proposal(const PoissonInterpolator& I, int segment, Proposal& out) const;
  // Inserts the proposals for the flagged segments as keys of the Poisson route.
  Status add_proposals();
  // Adds to frame f the velocity correction dv * h(s) * W / (1 - 1/W)^2 with h(s) = s^2 (s - 1), the
  // Hermite basis of zero value and slope at the window's start and zero value, unit slope at the
  // target (s = 1): it vanishes at both ends (keys stay exact) and makes the last step, X(N) - X(N-1),
  // equal to the shot's step exactly. On the vertex result rather than the gradients because the
  // velocity to match is per vertex and the correction is smooth and small against the motion.
  void match_velocity(int f, PrerollMethod method, Vertices& X) const;
};

}  // namespace rigless::preroll
