// Full-body FABRIK (Aristidou & Lasenby 2011; SAUCE D5.9 §4.2) on any joint tree of the data
// model, with joint limits in both passes and deadlock recovery. It returns a pose, not only
// points: each pass turns the moved positions back into local rotations by the smallest rotation
// from the old to the new child direction, so the animator's twist is kept.
//
// Use (one call per frame; see prepare() for many solves of one structure):
//   FabrikSolver ik;
//   ik.skeleton = &asset.skeleton;
//   ik.pose_local = &frame_local;            // optional, default rest pose
//   ik.limits = &limits;                     // optional, #J
//   ik.effectors = {{foot_l, target_l}, {foot_r, target_r}};
//   FabrikResult r;
//   Status s = ik.run(r);                    // r.local is the new frame, r.residuals per effector
//
// What moves: the joints on the paths from each effector up to its chain root. The top joint of
// those paths (a base) keeps its position, its rotation is free; everything else follows by FK.
// A joint with several moving children (a sub-base) takes the mean of their proposed positions
// and the rotation that best fits all its child directions (their mean direction alone can be ~0,
// e.g. a pelvis with the spine up and both legs down). Bone lengths are kept within
// [length_min, length_max] × the rest length (exactly the rest length by default).
// One effector whose chain has no rotation limit and no target orientation, from a held base,
// takes a fast path that prepare() picks by itself: the same algorithm on flat position arrays,
// with the same results bit for bit, and the pose recovered only when asked for.
// Deterministic: the same inputs give bit-identical outputs.
#pragma once
#include <memory>
#include <vector>

#include "../core/skeleton.h"
#include "../core/status.h"
#include "constraints.h"

namespace rigless {

namespace ik_detail {
struct FabrikState;  // fabrik_solver.cpp
}

struct IkEffector {
  int joint = -1;                            // effector joint index; validation fails outside [0, #J)
  Vec3 target_model = Vec3::Zero();          // target position, model space (metres); must be finite
  bool has_orientation = false;              // also set the effector's model rotation (within its limits)
  Quat orientation_model = Quat::Identity();
  int chain_root = -1;  // highest joint this effector may move, held in place (e.g. the hips for a leg);
                        // -1 = the skeleton root. Must be the effector or one of its ancestors.
};

struct FabrikResult {
  std::vector<Transform> local;       // #J output pose, local; rotations, and translations when stretched
  std::vector<Vec3> model_positions;  // #J joint positions of `local`, model space
  std::vector<float> residuals;       // #E distance from each effector to its target (metres)
  int iterations = 0;                 // forward+backward passes over all attempts
  int deadlock_restarts = 0;          // restarts after a detected deadlock (0 = recovery never ran)
  bool converged = false;             // every residual <= tolerance
};

// Prepared structure and scratch memory of solves; reuse one across calls to avoid allocations.
class FabrikContext {
 public:
  FabrikContext();
  ~FabrikContext();
  FabrikContext(FabrikContext&&) noexcept;
  FabrikContext& operator=(FabrikContext&&) noexcept;

  // The chain fast path, when the last prepare() or run() took it (empty otherwise):
  const std::vector<int>& chain_joints() const;      // #K joints of the effector's chain, base first
  const std::vector<Vec3>& chain_positions() const;  // #K their model positions after the last solve

 private:
  friend struct FabrikSolver;
  std::unique_ptr<ik_detail::FabrikState> state_;
};

struct FabrikSolver {
  const Skeleton* skeleton = nullptr;                  // required, must validate (parents first, no cycles)
  const std::vector<Transform>* pose_local = nullptr;  // #J start pose, local; null = rest pose
  const std::vector<JointLimits>* limits = nullptr;    // #J per-joint limits; null = unlimited, rest lengths
  std::vector<IkEffector> effectors;                   // at least one, each joint at most once
  bool fixed_root = true;       // false: a chain that reaches a skeleton root may translate it
  float tolerance = 1e-3f;      // metres; solved when every effector is this close to its target
  int max_iterations = 32;      // per attempt, >= 1
  int deadlock_window = 4;      // k: no progress (summed error falls < tolerance/100) over k iterations
  float deadlock_step = 0.1745329f;  // radians the stuck chains turn towards their target per restart;
                                     // restarts stop after a full turn (0, 2π]
  bool chain_path = true;  // prepare() and run() take the chain fast path where it applies; false:
                           // always the tree path (the reference the fast path is tested against)

  // Checks every input; names the joint or effector at fault. Zero-length bones on a chain fail.
  Status validate() const;
  // The four settings above (tolerance to deadlock_step), also checked by validate().
  Status validate_settings() const;
  // Validates, prepares, then solves. Always bounded: an unreachable target yields the best pose found.
  Status run(FabrikResult& out) const;
  Status run(FabrikResult& out, FabrikContext& context) const;

  // Many solves on one structure (a benchmark, a live drag): prepare() validates everything and
  // sets up the topology, limit frames and, for the rest pose, the start FK once, on the chain
  // fast path when it applies; solve_prepared() then checks only the settings, targets and start
  // pose and solves. Between the two calls the skeleton, the limits and the effectors' joints and
  // chain roots must not change (the context refuses another skeleton, limits array, effector set
  // or pose kind); targets, orientations, settings and the values of pose_local may. Results
  // equal run()'s bit for bit.
  Status prepare(FabrikContext& context) const;
  Status solve_prepared(FabrikResult& out, FabrikContext& context) const;

  // prepare() that insists on the chain fast path (a drag handle, the benchmark): refuses, saying
  // why, several effectors, a target orientation, a rotation limit on the chain or a free root.
  Status prepare_chain(FabrikContext& context) const;
  // On a context prepare_chain() set up: solves without recovering the pose. out gets residuals,
  // iterations, restarts and converged of the solved positions (context.chain_positions());
  // out.local and out.model_positions are left as they were.
  Status solve_chain(FabrikResult& out, FabrikContext& context) const;
  // The pose of the context's last solve_chain() into out.local and out.model_positions (FK);
  // returns the residual measured on that FK (out.residuals keep those of the positions).
  float chain_pose(FabrikResult& out, FabrikContext& context) const;

 private:
  Status validate_structure() const;  // skeleton, limits, effector joints and chain roots
  Status validate_inputs() const;     // settings, targets, orientations, start pose
  Status chain_path_refusal() const;  // why the chain fast path does not apply (success: it does)
  Status prepare(FabrikContext& context, bool chain_only) const;
  Status check_prepared(FabrikContext& context) const;
  void solve(FabrikResult& out, ik_detail::FabrikState& state, bool with_pose) const;
};

}  // namespace rigless
