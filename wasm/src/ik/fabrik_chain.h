// Internal to FabrikSolver (fabrik_solver.cpp): the single-chain fast path its prepare() picks
// for one effector whose chain, from a held base, has no rotation limit and no target
// orientation. The same algorithm and results as the tree path with that one effector
// (bone-length limits and deadlock recovery included), bit for bit, on flat position arrays: a
// solve allocates nothing (but the first after a change of deadlock_window) and computes no
// quaternion (but to turn the chain on a deadlock restart). The pose (local rotations that keep
// the start pose's twist, as the tree path's) is recovered only when asked for.
#pragma once
#include <vector>

#include "../core/skeleton.h"
#include "constraints.h"

namespace rigless {
struct FabrikSolver;
}

namespace rigless::ik_detail {

class FabrikChain {
 public:
  struct Stats {
    float residual = 0.0f;      // distance from the effector to the target (metres), best pass
    int iterations = 0;         // forward+backward passes over all attempts
    int deadlock_restarts = 0;  // restarts after a detected deadlock
    bool converged = false;     // residual <= tolerance
  };

  // Sets up the chain of `effector` up to `chain_root` (-1 = the skeleton root) from the start
  // pose (null = rest pose), with the bone-length limits of `limits` (#J, null = rest lengths).
  // Expects inputs FabrikSolver::validate() accepted; keeps no reference to its arguments.
  void prepare(const Skeleton& skeleton, int effector, int chain_root, const std::vector<JointLimits>* limits,
               const std::vector<Transform>* pose_local);
  // Solves for a finite model-space target with the settings of `job` (already validated).
  void solve(const Vec3& target_model, const FabrikSolver& job);

  const Stats& stats() const { return stats_; }
  const std::vector<int>& joints() const { return joints_; }    // #K skeleton joints, base first
  const std::vector<Vec3>& positions() const { return best_; }  // #K model positions of the last solve

  // #J local pose of the last solve (the start pose off the chain) and its #J model positions by
  // FK. Returns the residual measured on that FK.
  float pose(std::vector<Transform>& local, std::vector<Vec3>& model_positions);

 private:
  void place(const Quat& base_local, std::vector<Vec3>& out) const;
  void start_attempt(int attempt, const Vec3& target, float step);
  void pass(const Vec3& target, bool straight);
  bool restart_may_help(const Vec3& target, float tolerance) const;
  int size() const { return static_cast<int>(joints_.size()); }

  // Per chain joint k (base k = 0, effector k = K-1); bone k joins k-1 and k.
  std::vector<int> joints_;
  std::vector<Vec3> start_;               // #K start model positions (lengths inside the limits)
  std::vector<Vec3> start_translation_;   // #K local offsets of the start pose, lengths clamped
  std::vector<Vec3> pos_, fwd_, best_;    // #K current, forward-pass and best positions
  std::vector<Vec3> straight_;            // #K the straight line towards an unreachable target
  std::vector<float> len_min_, len_max_;  // #K model bone lengths allowed (k >= 1)
  std::vector<float> history_;            // ring of deadlock_window summed errors
  float reach_ = 0.0f, fold_ = 0.0f;      // longest reach, longest bone's min+max
  Stats stats_;
  Vec3 target_ = Vec3::Zero();            // of the last solve

  // For pose(): the start pose and what the tree path's recovery reads.
  std::vector<int> parents_;
  std::vector<Transform> start_local_;        // #J
  std::vector<Quat> start_rot_;               // #J model rotations of the start pose
  std::vector<Vec3> start_fk_, model_scale_;  // #J model positions (unclamped) and scales
  std::vector<Vec3> unit_offset_;             // #K local offset direction of bone k
  std::vector<float> model_per_local_;        // #K model length per local length of bone k
  std::vector<Quat> rot_;                     // #J scratch
};

}  // namespace rigless::ik_detail
