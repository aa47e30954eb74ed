// Internal to FabrikSolver (fabrik_solver.cpp): the tree path, for any joint tree, several
// effectors, rotation limits and target orientations, and its scratch memory.
#pragma once
#include <vector>

#include "directions.h"
#include "fabrik_solver.h"

namespace rigless::ik_detail {

// Per joint #J unless said; reused across solves so that a solve allocates nothing.
struct TreeScratch {
  std::vector<char> active, is_base, has_fwd_rot, straight;
  std::vector<int> order, effector_of, child_start, children, chain_joint;
  std::vector<JointFrame> frames;
  std::vector<Vec3> unit_offset, pos, fwd_pos, model_scale, start_pos, fit_from, fit_to, best_pos;
  std::vector<float> len_min, len_max, model_per_local, reach;
  std::vector<Quat> rot, fwd_rot, start_rot, best_rot;
  std::vector<Transform> state, start, best;
  std::vector<float> residuals, best_residuals, history;
  bool rotation_limits = false;  // some active joint limits its rotation
  bool positions_only = false;   // no rotation limits nor target orientations: passes move positions only
};

// The tree path over one skeleton (any effectors, limits, orientations); its working state lives
// in the caller's FabrikContext. setup_topology() and setup_pose() prepare, solve() solves.
class FabrikTree {
 public:
  FabrikTree(const FabrikSolver& job, TreeScratch& c) : job_(job), sk_(*job.skeleton), c_(c), n_(sk_.joint_count()) {}

  void setup_topology();
  void setup_pose();
  // Attempts until every effector is within tolerance, progress stops for good, or the restarts run out.
  void solve(FabrikResult& out);

 private:
  void start_attempt(int attempt);
  void forward();
  void straighten_unreachable();
  void backward();            // positions and rotations, for rotation limits and orientation targets
  void backward_positions();  // positions only; a joint with several children keeps a rigid rotation
  float measure();  // fills c_.residuals; returns their sum
  bool all_within() const;
  bool any_reachable_unsolved() const;
  void keep_best(float total, float& best_total);
  void finish(FabrikResult& out);
  void pass() {
    forward();
    if (c_.positions_only) backward_positions();
    else backward();
  }
  int kids_begin(int j) const { return c_.child_start[j]; }
  int kids_end(int j) const { return c_.child_start[j + 1]; }
  const Transform& input(int j) const { return job_.pose_local ? (*job_.pose_local)[j] : sk_.rest_local[j]; }
  const JointLimits* limit(int j) const { return job_.limits ? &(*job_.limits)[j] : nullptr; }
  Quat parent_rot(int j) const { return sk_.parents[j] < 0 ? Quat::Identity() : c_.rot[sk_.parents[j]]; }
  Quat constrained(int j, const Quat& q_local) const;
  // Model rotation from the child directions in c_.fit_from[0, n) to those in c_.fit_to: the
  // smallest rotation for one child (keeps the twist), the best fit for several.
  Quat turn_towards(int n) const {
    return n == 1 ? rotation_between(c_.fit_from[0], c_.fit_to[0])
                  : fit_rotation(c_.fit_from.data(), c_.fit_to.data(), n);
  }
  static Quat fit_rotation(const Vec3* from, const Vec3* to, int count);
  Vec3 collinear_turn_axis(int chain_joint, int effector, const Vec3& to_effector) const;
  void fk_active();
  void recover_local();  // c_.best from c_.best_pos, c_.best_rot (position-only solves)

  const FabrikSolver& job_;
  const Skeleton& sk_;
  TreeScratch& c_;
  const int n_;
};

}  // namespace rigless::ik_detail
