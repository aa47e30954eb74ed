// Full-body FABRIK (Aristidou & Lasenby 2011; SAUCE D5.9 §4.2) on any joint tree of the data
// model, with joint limits in both passes and deadlock recovery. It returns a pose, not only
// points: each pass turns the moved positions back into local rotations by the smallest rotation
// from the old to the new child direction, so the animator's twist is kept.
//
// Use (one call per frame):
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
// Deterministic: the same inputs give bit-identical outputs.
#pragma once
#include <vector>

#include "../core/skeleton.h"
#include "../core/status.h"
#include "constraints.h"

namespace rigless {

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

// Scratch memory of a solve; reuse one across calls to avoid allocations.
struct FabrikContext {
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
  // What FabrikSolver::prepare() checked and set up (null skeleton = not prepared).
  const Skeleton* prepared_skeleton = nullptr;
  const std::vector<JointLimits>* prepared_limits = nullptr;
  std::vector<int> prepared_effectors;  // #E*2: joint, chain root
  bool prepared_rest_pose = false;      // prepared with pose_local == null, so the start FK is cached
};

namespace detail { class Solve; }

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

  // Checks every input; names the joint or effector at fault. Zero-length bones on a chain fail.
  Status validate() const;
  // Validates, then solves. Always bounded: an unreachable target yields the best pose found.
  Status run(FabrikResult& out) const;
  Status run(FabrikResult& out, FabrikContext& context) const;

  // Many solves on one structure (a benchmark, a live drag): prepare() validates everything and
  // sets up the topology, limit frames and, for the rest pose, the start FK once; solve_prepared()
  // then checks only the settings, targets and start pose and solves. Between the two calls the
  // skeleton, the limits and the effectors' joints and chain roots must not change (the context
  // refuses another skeleton, limits array, effector set or pose kind); targets, orientations,
  // settings and the values of pose_local may. Results equal run()'s bit for bit.
  Status prepare(FabrikContext& context) const;
  Status solve_prepared(FabrikResult& out, FabrikContext& context) const;

 private:
  Status validate_structure() const;  // skeleton, limits, effector joints and chain roots
  Status validate_inputs() const;     // settings, targets, orientations, start pose
  void iterate(detail::Solve& solve, FabrikResult& out) const;
};

}  // namespace rigless
