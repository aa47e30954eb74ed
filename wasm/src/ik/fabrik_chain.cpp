#include "fabrik_chain.h"

#include <algorithm>
#include <cmath>

#include "directions.h"
#include "fabrik_solver.h"

namespace rigless::ik_detail {

namespace {
constexpr float kTwoPi = 6.28318531f;
}

void FabrikChain::prepare(const Skeleton& sk, int effector, int chain_root, const std::vector<JointLimits>* limits,
                          const std::vector<Transform>* pose_local) {
  joints_.clear();
  for (int j = effector; j >= 0; j = sk.parents[j]) {
    joints_.push_back(j);
    if (j == chain_root) break;
  }
  std::reverse(joints_.begin(), joints_.end());  // base first

  // Start pose FK over every joint, as the tree path's.
  const int n = sk.joint_count();
  parents_ = sk.parents;
  start_local_.resize(n);
  start_rot_.resize(n);
  start_fk_.resize(n);
  model_scale_.resize(n);
  rot_.resize(n);
  for (int j = 0; j < n; ++j) {
    Transform t = pose_local ? (*pose_local)[j] : sk.rest_local[j];
    t.rotation.normalize();
    start_local_[j] = t;
    const int p = sk.parents[j];
    if (p < 0) {
      start_rot_[j] = t.rotation;
      start_fk_[j] = t.translation;
      model_scale_[j] = t.scale;
    } else {
      start_rot_[j] = (start_rot_[p] * t.rotation).normalized();
      start_fk_[j] = start_fk_[p] + start_rot_[p] * model_scale_[p].cwiseProduct(t.translation);
      model_scale_[j] = model_scale_[p].cwiseProduct(t.scale);
    }
  }

  // Bones: direction from the start pose, length range from the rest pose.
  const int k_count = size();
  unit_offset_.assign(k_count, Vec3::Zero());
  model_per_local_.assign(k_count, 1.0f);
  len_min_.assign(k_count, 0.0f);
  len_max_.assign(k_count, 0.0f);
  start_translation_.assign(k_count, Vec3::Zero());
  bool clamped = false;
  for (int k = 1; k < k_count; ++k) {
    const int j = joints_[k], p = joints_[k - 1];
    const JointLimits* l = limits ? &(*limits)[j] : nullptr;
    unit_offset_[k] = start_local_[j].translation.normalized();
    model_per_local_[k] = model_scale_[p].cwiseProduct(unit_offset_[k]).norm();
    const float rest_len = model_scale_[p].cwiseProduct(sk.rest_local[j].translation).norm();
    len_min_[k] = rest_len * (l ? l->length_min : 1.0f);
    len_max_[k] = rest_len * (l ? l->length_max : 1.0f);
    // The solve starts inside the length limits, so that even an unsolved result keeps them.
    start_translation_[k] = start_local_[j].translation;
    const float len = model_per_local_[k] * start_translation_[k].norm();
    const float ok = std::clamp(len, len_min_[k], len_max_[k]);
    if (ok != len) {
      start_translation_[k] = unit_offset_[k] * (ok / model_per_local_[k]);
      clamped = true;
    }
  }
  reach_ = fold_ = 0.0f;
  for (int k = k_count - 1; k >= 1; --k) {  // effector first, as the tree path sums
    reach_ += len_max_[k];
    fold_ = std::max(fold_, len_min_[k] + len_max_[k]);
  }
  start_.resize(k_count);
  if (clamped) place(start_local_[joints_[0]].rotation, start_);
  else
    for (int k = 0; k < k_count; ++k) start_[k] = start_fk_[joints_[k]];
  pos_ = start_;
  fwd_ = start_;
  straight_ = start_;
  best_ = start_;
  target_ = start_.back();
  stats_ = Stats{};
  stats_.converged = true;
}

// Chain positions by FK from the base's local rotation and the clamped start offsets.
void FabrikChain::place(const Quat& base_local, std::vector<Vec3>& out) const {
  const int base = joints_[0], p = parents_[base];
  Quat r = p < 0 ? base_local : Quat(start_rot_[p] * base_local);
  out[0] = start_fk_[base];
  for (size_t k = 1; k < joints_.size(); ++k) {
    out[k] = out[k - 1] + r * model_scale_[joints_[k - 1]].cwiseProduct(start_translation_[k]);
    r = r * start_local_[joints_[k]].rotation;
  }
}

// Attempt 0 starts from the start pose; attempt k turns the chain about its base by k·step
// towards the target, alternating in sign (+s, -s, +2s, ...) as the tree path does.
void FabrikChain::start_attempt(int attempt, const Vec3& target, float step) {
  if (attempt == 0) {
    std::copy(start_.begin(), start_.end(), pos_.begin());
    return;
  }
  const float angle = static_cast<float>((attempt + 1) / 2) * step * (attempt % 2 ? 1.0f : -1.0f);
  const int base = joints_[0], p = parents_[base];
  const Vec3 to_effector = start_fk_[joints_.back()] - start_fk_[base];
  const Vec3 to_target = target - start_fk_[base];
  Vec3 axis = to_effector.cross(to_target);
  if (axis.squaredNorm() < 1e-10f * std::max(1e-6f, to_effector.squaredNorm() * to_target.squaredNorm()))
    axis = ik_detail::any_perpendicular(to_effector.squaredNorm() > 1e-12f ? to_effector : Vec3::UnitY());
  const Quat turn(Eigen::AngleAxisf(angle, axis.normalized()));
  const Quat rp = p < 0 ? Quat::Identity() : start_rot_[p];
  place((rp.conjugate() * turn * rp * start_local_[base].rotation).normalized(), pos_);
}

// One forward pass (effector to base) and one backward pass (base to effector) on positions.
void FabrikChain::pass(const Vec3& target, bool straight) {
  const int last = size() - 1;
  Vec3* pos = pos_.data();
  const Vec3* fwd = straight ? straight_.data() : fwd_.data();
  if (!straight) {
    Vec3* f = fwd_.data();
    f[last] = target;
    for (int k = last - 1; k >= 1; --k) {
      const Vec3 d = pos[k] - f[k + 1];
      const float len = d.norm();
      const Vec3 dir = len > 1e-9f ? Vec3(d / len) : Vec3((pos[k] - pos[k + 1]).normalized());
      f[k] = f[k + 1] + dir * std::clamp(len, len_min_[k + 1], len_max_[k + 1]);
    }
  }
  for (int k = 0; k < last; ++k) {
    Vec3 d = fwd[k + 1] - pos[k];
    float len = d.norm();
    if (!(len > 1e-9f)) {  // proposal on the joint: keep the bone's direction
      d = pos[k + 1] - pos[k];
      len = d.norm();
      if (!(len > 1e-9f)) continue;
    }
    pos[k + 1] = pos[k] + d * (std::clamp(len, len_min_[k + 1], len_max_[k + 1]) / len);
  }
}

// A restart can only help a target inside the chain's reach shell (as in the tree path).
bool FabrikChain::restart_may_help(const Vec3& target, float tolerance) const {
  if (stats_.residual <= tolerance) return false;
  const float d = (target - start_fk_[joints_[0]]).norm();
  return d < reach_ - tolerance && d > fold_ - reach_ + tolerance;
}

void FabrikChain::solve(const Vec3& target, const FabrikSolver& job) {
  const float tolerance = job.tolerance;
  const int last = size() - 1;
  const int window = job.deadlock_window;
  if (static_cast<int>(history_.size()) != window) history_.assign(window, 0.0f);
  target_ = target;

  // Out of reach: every pass proposes the straight line towards the target (as the tree path).
  const Vec3 to_target = target - start_[0];
  const float distance = to_target.norm();
  const bool straight = last > 0 && distance > reach_;
  if (straight) {
    const Vec3 dir = to_target / distance;
    float along = reach_;
    for (int k = last; k >= 1; --k) {
      straight_[k] = start_[0] + dir * along;
      along -= len_max_[k];
    }
  }

  stats_ = Stats{};
  stats_.residual = INFINITY;
  for (int attempt = 0;; ++attempt) {
    start_attempt(attempt, target, job.deadlock_step);
    float total = (pos_[last] - target).norm();
    if (total < stats_.residual) {
      stats_.residual = total;
      std::copy(pos_.begin(), pos_.end(), best_.begin());
    }
    bool stuck = false;
    for (int it = 0, h = 0; it < job.max_iterations && !(total <= tolerance); ++it) {
      history_[h++ % window] = total;
      pass(target, straight);
      ++stats_.iterations;
      total = (pos_[last] - target).norm();
      if (total < stats_.residual) {
        stats_.residual = total;
        std::copy(pos_.begin(), pos_.end(), best_.begin());
      }
      // No progress over the window (the entry written `window` passes ago is next in the ring).
      if (h >= window && history_[h % window] - total < 0.01f * tolerance) {
        stuck = !(total <= tolerance);
        if (stuck) break;
      }
    }
    if (total <= tolerance || !stuck) break;
    const int max_restarts = static_cast<int>(std::ceil(kTwoPi / job.deadlock_step - 1e-4f)) - 1;
    if (attempt >= max_restarts || !restart_may_help(target, tolerance)) break;
    ++stats_.deadlock_restarts;
  }
  stats_.converged = stats_.residual <= tolerance;
}

// The tree path's recovery: each chain joint turns from its start model rotation by the smallest
// rotation from its start to its solved bone direction (keeps the start twist); the effector keeps
// its local rotation. Then FK of the whole pose, as the tree path's result.
float FabrikChain::pose(std::vector<Transform>& local, std::vector<Vec3>& model) {
  local = start_local_;
  const int last = size() - 1;
  for (int k = 0; k <= last; ++k) {
    const int j = joints_[k], p = parents_[j];
    const Quat rp = p < 0 ? Quat::Identity() : (k > 0 ? rot_[p] : start_rot_[p]);
    Transform& t = local[j];
    Quat r;
    if (k < last) {
      const int ch = joints_[k + 1];
      r = ik_detail::rotation_between(start_fk_[ch] - start_fk_[j], best_[k + 1] - best_[k]) * start_rot_[j];
    } else {
      r = rp * t.rotation;
    }
    r.normalize();
    t.rotation = (rp.conjugate() * r).normalized();
    rot_[j] = r;
    if (k < last)
      local[joints_[k + 1]].translation =
          unit_offset_[k + 1] * ((best_[k + 1] - best_[k]).norm() / model_per_local_[k + 1]);
  }
  const int n = static_cast<int>(local.size());
  model.resize(n);
  for (int j = 0; j < n; ++j) {
    const Transform& t = local[j];
    const int p = parents_[j];
    if (p < 0) {
      rot_[j] = t.rotation;
      model[j] = t.translation;
    } else {
      rot_[j] = rot_[p] * t.rotation;
      model[j] = model[p] + rot_[p] * model_scale_[p].cwiseProduct(t.translation);
    }
  }
  return (model[joints_.back()] - target_).norm();
}

}  // namespace rigless::ik_detail
