#include "fabrik_solver.h"

#include <algorithm>
#include <cmath>

#include "fabrik_chain.h"
#include "fabrik_tree.h"

namespace rigless {

namespace ik_detail {

// What a FabrikContext holds: the tree path's scratch or the chain fast path, and what prepare()
// checked and set up (null skeleton = not prepared).
struct FabrikState {
  TreeScratch tree;
  // Chain fast path.
  bool chain_path = false;
  FabrikChain chain;
  // Prepared structure.
  const Skeleton* prepared_skeleton = nullptr;
  const std::vector<JointLimits>* prepared_limits = nullptr;
  std::vector<int> prepared_effectors;  // #E*2: joint, chain root
  bool prepared_rest_pose = false;      // prepared with pose_local == null, so the start FK is cached
};

}  // namespace ik_detail

using ik_detail::FabrikState;

FabrikContext::FabrikContext() : state_(std::make_unique<FabrikState>()) {}
FabrikContext::~FabrikContext() = default;
FabrikContext::FabrikContext(FabrikContext&&) noexcept = default;
FabrikContext& FabrikContext::operator=(FabrikContext&&) noexcept = default;

const std::vector<int>& FabrikContext::chain_joints() const {
  static const std::vector<int> none;
  return state_->chain_path ? state_->chain.joints() : none;
}

const std::vector<Vec3>& FabrikContext::chain_positions() const {
  static const std::vector<Vec3> none;
  return state_->chain_path ? state_->chain.positions() : none;
}

namespace {

bool finite_transform(const Transform& t) {
  return t.translation.allFinite() && t.rotation.coeffs().allFinite() && t.scale.allFinite();
}

constexpr float kTwoPi = 6.28318531f;

// Settings, targets and start pose: what may change between solves of a prepared context, and
// (bones) that no bone a chain moves has zero length. Expects a valid structure.
Status check_inputs(const FabrikSolver& job, bool bones) {
  const Skeleton& sk = *job.skeleton;
  const std::vector<Transform>* pose_local = job.pose_local;
  const std::vector<IkEffector>& effectors = job.effectors;
  const int n = sk.joint_count();
  if (pose_local) {
    if (static_cast<int>(pose_local->size()) != n)
      return Status::error("IK pose has " + std::to_string(pose_local->size()) + " joints, the skeleton " +
                           std::to_string(n));
    for (int j = 0; j < n; ++j)
      if (!finite_transform((*pose_local)[j]) || (*pose_local)[j].rotation.norm() < 1e-6f)
        return Status::error("IK pose: joint '" + sk.names[j] + "' has a non-finite or zero transform");
  }
  if (Status s = job.validate_settings(); !s) return s;
  for (size_t e = 0; e < effectors.size(); ++e) {
    const IkEffector& eff = effectors[e];
    const auto name = [&] { return "IK effector " + std::to_string(e) + " ('" + sk.names[eff.joint] + "')"; };
    if (!eff.target_model.allFinite()) return Status::error(name() + ": target is not a finite position");
    if (eff.has_orientation && (!eff.orientation_model.coeffs().allFinite() || eff.orientation_model.norm() < 1e-6f))
      return Status::error(name() + ": target orientation is not a finite rotation");
    // Every bone the chain moves needs a direction.
    for (int j = eff.joint; bones && j != eff.chain_root && sk.parents[j] >= 0; j = sk.parents[j]) {
      const Vec3& rest = sk.rest_local[j].translation;
      const Vec3& now = pose_local ? (*pose_local)[j].translation : rest;
      if (rest.norm() < 1e-6f || now.norm() < 1e-6f)
        return Status::error(name() + ": zero-length bone: joint '" + sk.names[j] + "' sits on its parent '" +
                             sk.names[sk.parents[j]] + "' (choose a chain root below it)");
    }
  }
  return Status::success();
}

}  // namespace

Status FabrikSolver::validate_structure() const {
  if (!skeleton) return Status::error("IK: no skeleton given");
  // The structure the solver relies on (Skeleton::validate also hashes every name, which costs
  // more than a small solve and does not matter here).
  const Skeleton& sk = *skeleton;
  const int n = sk.joint_count();
  if (n == 0 || static_cast<int>(sk.parents.size()) != n || static_cast<int>(sk.rest_local.size()) != n)
    return Status::error("IK skeleton: no joints, or its arrays differ in size");
  for (int j = 0; j < n; ++j) {
    if (sk.parents[j] < -1 || sk.parents[j] >= j)
      return Status::error("IK skeleton: joint '" + sk.names[j] + "' has parent " + std::to_string(sk.parents[j]) +
                           ": parents must come before children (cyclic or out of order)");
    if (!finite_transform(sk.rest_local[j]))
      return Status::error("IK skeleton: joint '" + sk.names[j] + "' has a non-finite rest transform");
  }
  if (limits) {
    if (static_cast<int>(limits->size()) != n)
      return Status::error("IK limits have " + std::to_string(limits->size()) + " joints, the skeleton " +
                           std::to_string(n));
    for (int j = 0; j < n; ++j)
      if (Status s = (*limits)[j].validate(sk.names[j]); !s) return Status::error("IK limits: " + s.message);
  }
  if (effectors.empty()) return Status::error("IK: no effectors given");
  for (size_t e = 0; e < effectors.size(); ++e) {
    const IkEffector& eff = effectors[e];
    // Messages are built only on failure.
    const auto who = [&] { return "IK effector " + std::to_string(e); };
    if (eff.joint < 0 || eff.joint >= n)
      return Status::error(who() + ": joint index " + std::to_string(eff.joint) + " is not in the skeleton");
    const auto name = [&] { return who() + " ('" + sk.names[eff.joint] + "')"; };
    for (size_t other = 0; other < e; ++other)
      if (effectors[other].joint == eff.joint) return Status::error(name() + ": the joint is already an effector");
    if (eff.chain_root >= n || eff.chain_root < -1)
      return Status::error(name() + ": chain root " + std::to_string(eff.chain_root) + " is not in the skeleton");
    bool found = eff.chain_root < 0;
    for (int j = eff.joint; j >= 0 && !found; j = sk.parents[j]) found = j == eff.chain_root;
    if (!found)
      return Status::error(name() + ": chain root '" + sk.names[eff.chain_root] + "' is not one of its ancestors");
  }
  return Status::success();
}

Status FabrikSolver::validate_inputs() const { return check_inputs(*this, true); }

Status FabrikSolver::validate_settings() const {
  if (!(tolerance > 0) || !std::isfinite(tolerance)) return Status::error("IK: tolerance must be > 0");
  if (max_iterations < 1) return Status::error("IK: max_iterations must be >= 1");
  if (deadlock_window < 1) return Status::error("IK: deadlock_window must be >= 1");
  if (!(deadlock_step > 0 && deadlock_step <= kTwoPi))
    return Status::error("IK: deadlock_step must lie in (0, 2pi] radians");
  return Status::success();
}

Status FabrikSolver::validate() const {
  if (Status s = validate_structure(); !s) return s;
  return validate_inputs();
}

// The chain fast path solves one effector's chain on positions from a held base; expects a valid structure.
Status FabrikSolver::chain_path_refusal() const {
  if (effectors.size() != 1) return Status::error("IK chain: the chain path solves one effector");
  const IkEffector& e = effectors[0];
  if (e.has_orientation) return Status::error("IK chain: the chain path does not take a target orientation");
  const Skeleton& sk = *skeleton;
  int base = e.joint;
  for (int j = e.joint; j >= 0; j = sk.parents[j]) {
    if (limits && (*limits)[j].limits_rotation())
      return Status::error("IK chain: joint '" + sk.names[j] +
                           "' limits its rotation, which the chain path does not do");
    base = j;
    if (j == e.chain_root) break;
  }
  if (sk.parents[base] < 0 && !fixed_root)
    return Status::error("IK chain: the chain path holds its base (fixedRoot must be true)");
  return Status::success();
}

Status FabrikSolver::run(FabrikResult& out) const {
  FabrikContext context;
  return run(out, context);
}

Status FabrikSolver::run(FabrikResult& out, FabrikContext& context) const {
  if (Status s = prepare(context, false); !s) return s;
  context.state_->prepared_skeleton = nullptr;  // run() leaves no promise for solve_prepared()
  solve(out, *context.state_, true);
  return Status::success();
}

Status FabrikSolver::prepare(FabrikContext& context) const { return prepare(context, false); }

Status FabrikSolver::prepare_chain(FabrikContext& context) const { return prepare(context, true); }

Status FabrikSolver::prepare(FabrikContext& context, bool chain_only) const {
  FabrikState& c = *context.state_;
  c.prepared_skeleton = nullptr;
  if (Status s = validate(); !s) return s;
  const Status refusal = chain_path_refusal();
  if (chain_only && !refusal) return refusal;
  c.chain_path = refusal.ok && (chain_path || chain_only);
  if (c.chain_path) {
    c.chain.prepare(*skeleton, effectors[0].joint, effectors[0].chain_root, limits, pose_local);
  } else {
    ik_detail::FabrikTree tree(*this, c.tree);
    tree.setup_topology();
    tree.setup_pose();
  }
  c.prepared_skeleton = skeleton;
  c.prepared_limits = limits;
  c.prepared_rest_pose = pose_local == nullptr;
  c.prepared_effectors.clear();
  for (const IkEffector& e : effectors)
    c.prepared_effectors.insert(c.prepared_effectors.end(), {e.joint, e.chain_root});
  return Status::success();
}

// The same structure as at prepare(), and valid inputs; a new start pose is set up.
Status FabrikSolver::check_prepared(FabrikContext& context) const {
  FabrikState& c = *context.state_;
  bool same = c.prepared_skeleton == skeleton && skeleton && c.prepared_limits == limits &&
              c.prepared_effectors.size() == 2 * effectors.size() && c.prepared_rest_pose == (pose_local == nullptr);
  for (size_t e = 0; same && e < effectors.size(); ++e)
    same =
        c.prepared_effectors[2 * e] == effectors[e].joint && c.prepared_effectors[2 * e + 1] == effectors[e].chain_root;
  if (!same)
    return Status::error("IK: the context was not prepared for this skeleton, limits, effectors and start pose kind");
  // The rest pose's bones were checked by prepare(); a start pose may have changed.
  if (Status s = check_inputs(*this, pose_local != nullptr); !s) return s;
  if (pose_local && c.chain_path) {
    c.chain.prepare(*skeleton, effectors[0].joint, effectors[0].chain_root, limits, pose_local);
  } else if (pose_local) {
    ik_detail::FabrikTree tree(*this, c.tree);
    tree.setup_pose();
  }
  return Status::success();
}

Status FabrikSolver::solve_prepared(FabrikResult& out, FabrikContext& context) const {
  if (Status s = check_prepared(context); !s) return s;
  solve(out, *context.state_, true);
  return Status::success();
}

Status FabrikSolver::solve_chain(FabrikResult& out, FabrikContext& context) const {
  if (Status s = check_prepared(context); !s) return s;
  if (!context.state_->chain_path) return Status::error("IK chain: the context was not prepared by prepare_chain()");
  solve(out, *context.state_, false);
  return Status::success();
}

float FabrikSolver::chain_pose(FabrikResult& out, FabrikContext& context) const {
  FabrikState& c = *context.state_;
  return c.chain_path ? c.chain.pose(out.local, out.model_positions) : INFINITY;
}

// A prepared solve on either path; with_pose, the chain path's result is that of the tree path
// (residuals and converged measured on the FK of the pose).
void FabrikSolver::solve(FabrikResult& out, FabrikState& c, bool with_pose) const {
  if (!c.chain_path) {
    ik_detail::FabrikTree(*this, c.tree).solve(out);
    return;
  }
  c.chain.solve(effectors[0].target_model, *this);
  const ik_detail::FabrikChain::Stats& r = c.chain.stats();
  out.residuals.assign(1, r.residual);
  out.iterations = r.iterations;
  out.deadlock_restarts = r.deadlock_restarts;
  out.converged = r.converged;
  if (!with_pose) return;
  out.residuals[0] = c.chain.pose(out.local, out.model_positions);
  out.converged = out.residuals[0] <= tolerance;
}

}  // namespace rigless
