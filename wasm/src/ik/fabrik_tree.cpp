#include "fabrik_tree.h"

#include <algorithm>
#include <cmath>

#include "fabrik_solver.h"

namespace rigless::ik_detail {

namespace {
constexpr float kTwoPi = 6.28318531f;
constexpr float kTiny = 1e-12f;
}  // namespace

// Rotation that best turns the unit directions `from` onto `to` (max Σ to·R from), by the
// iteration of Müller et al. 2016 ("A robust method to extract the rotational part of
// deformations") from the identity. Used where a joint has several children: their mean
// direction can be ~0 (a pelvis: spine up, legs down), their fit never is.
Quat FabrikTree::fit_rotation(const Vec3* from, const Vec3* to, int count) {
  Quat q = Quat::Identity();
  for (int it = 0; it < 16; ++it) {
    Vec3 num = Vec3::Zero();
    float den = 0.0f;
    for (int i = 0; i < count; ++i) {
      const Vec3 f = q * from[i];
      num += f.cross(to[i]);
      den += f.dot(to[i]);
    }
    const Vec3 omega = num / (std::abs(den) + 1e-9f);
    const float angle = omega.norm();
    if (angle < 1e-7f) break;
    q = (Quat(Eigen::AngleAxisf(angle, omega / angle)) * q).normalized();
  }
  return q;
}

// What depends only on the structure (skeleton, effector joints and chain roots, limits' kinds):
// the moving joints, their active children, limit frames, chain joints, scratch sizes.
void FabrikTree::setup_topology() {
  TreeScratch& c = c_;
  c.active.assign(n_, 0);
  c.effector_of.assign(n_, -1);
  for (size_t e = 0; e < job_.effectors.size(); ++e) {
    const IkEffector& eff = job_.effectors[e];
    c.effector_of[eff.joint] = static_cast<int>(e);
    for (int j = eff.joint; j >= 0; j = sk_.parents[j]) {
      c.active[j] = 1;
      if (j == eff.chain_root) break;
    }
  }
  // Active children of active joints, compressed rows (children ascend, so the order is fixed).
  c.child_start.assign(n_ + 1, 0);
  c.is_base.assign(n_, 0);
  c.order.clear();
  for (int j = 0; j < n_; ++j) {
    if (!c.active[j]) continue;
    c.order.push_back(j);
    const int p = sk_.parents[j];
    if (p >= 0 && c.active[p]) ++c.child_start[p + 1];
    else c.is_base[j] = 1;
  }
  for (int j = 0; j < n_; ++j) c.child_start[j + 1] += c.child_start[j];
  c.children.assign(c.child_start[n_], 0);
  std::vector<int>& fill = c.chain_joint;  // reused as a cursor here, then as chain joints below
  fill.assign(c.child_start.begin(), c.child_start.end() - 1);
  for (int j : c.order) {
    const int p = sk_.parents[j];
    if (p >= 0 && c.active[p]) c.children[fill[p]++] = j;
  }

  c.frames.resize(n_);
  c.rotation_limits = false;
  for (int j : c.order) {
    if (const JointLimits* l = limit(j); l && l->limits_rotation()) {
      c.frames[j] = joint_frame(sk_, j);
      c.rotation_limits = true;
    }
  }
  // Without rotation limits or target orientations the passes need no joint rotation (but those of
  // joints with several children, which keep their children rigid); the pose is recovered at the end.
  c.positions_only = !c.rotation_limits;
  for (const IkEffector& e : job_.effectors) c.positions_only = c.positions_only && !e.has_orientation;

  // Chain joint of each effector: the top of the single-child path that ends at it, which a
  // deadlock restart turns.
  c.chain_joint.assign(job_.effectors.size(), -1);
  for (size_t e = 0; e < job_.effectors.size(); ++e) {
    int j = job_.effectors[e].joint;
    while (!c.is_base[j]) {
      const int p = sk_.parents[j];
      if (kids_end(p) - kids_begin(p) > 1 || c.effector_of[p] >= 0) break;
      j = p;
    }
    c.chain_joint[e] = j;
  }
  c.reach.assign(job_.effectors.size(), 0.0f);
  c.straight.assign(n_, 0);
  c.rot.resize(n_);
  c.pos.resize(n_);
  c.fwd_pos.resize(n_);
  c.fwd_rot.resize(n_);
  c.has_fwd_rot.assign(n_, 0);
  c.residuals.assign(job_.effectors.size(), 0.0f);
  c.history.clear();
  int most_children = 1;
  for (int j = 0; j < n_; ++j) most_children = std::max(most_children, kids_end(j) - kids_begin(j));
  c.fit_from.resize(most_children);
  c.fit_to.resize(most_children);
  c.unit_offset.assign(n_, Vec3::Zero());
  c.model_per_local.assign(n_, 1.0f);
  c.len_min.assign(n_, 0.0f);
  c.len_max.assign(n_, 0.0f);
}

// What depends on the start pose and the length limits: start FK, bone directions, length ranges, reach.
void FabrikTree::setup_pose() {
  TreeScratch& c = c_;
  // Start pose FK (TRS composition, as the rest of the core) over every joint.
  c.start.resize(n_);
  c.start_rot.resize(n_);
  c.start_pos.resize(n_);
  c.model_scale.resize(n_);
  for (int j = 0; j < n_; ++j) {
    Transform t = input(j);
    t.rotation.normalize();
    c.start[j] = t;
    const int p = sk_.parents[j];
    if (p < 0) {
      c.start_rot[j] = t.rotation;
      c.start_pos[j] = t.translation;
      c.model_scale[j] = t.scale;
    } else {
      c.start_rot[j] = (c.start_rot[p] * t.rotation).normalized();
      c.start_pos[j] = c.start_pos[p] + c.start_rot[p] * c.model_scale[p].cwiseProduct(t.translation);
      c.model_scale[j] = c.model_scale[p].cwiseProduct(t.scale);
    }
  }

  // Bone offsets: direction from the start pose, length range from the rest pose.
  for (int j : c.order) {
    if (c.is_base[j]) continue;
    const int p = sk_.parents[j];
    c.unit_offset[j] = c.start[j].translation.normalized();
    c.model_per_local[j] = c.model_scale[p].cwiseProduct(c.unit_offset[j]).norm();
    const float rest_len = c.model_scale[p].cwiseProduct(sk_.rest_local[j].translation).norm();
    const JointLimits* l = limit(j);
    c.len_min[j] = rest_len * (l ? l->length_min : 1.0f);
    c.len_max[j] = rest_len * (l ? l->length_max : 1.0f);
  }

  for (size_t e = 0; e < job_.effectors.size(); ++e) {
    c.reach[e] = 0.0f;
    for (int k = job_.effectors[e].joint; k != c.chain_joint[e]; k = sk_.parents[k]) c.reach[e] += c.len_max[k];
  }
}

void FabrikTree::fk_active() {
  for (int j : c_.order) {
    const int p = sk_.parents[j];
    const Transform& t = c_.state[j];
    if (c_.is_base[j]) {
      c_.pos[j] = p < 0 ? t.translation : c_.start_pos[j];
      c_.rot[j] = p < 0 ? t.rotation : Quat(c_.rot[p] * t.rotation);
    } else {
      c_.pos[j] = c_.pos[p] + c_.rot[p] * c_.model_scale[p].cwiseProduct(t.translation);
      c_.rot[j] = c_.rot[p] * t.rotation;
    }
  }
}

// Attempt 0 starts from the input pose; attempt k turns each stuck chain by k·step towards its target.
void FabrikTree::start_attempt(int attempt) {
  c_.state = c_.start;
  c_.rot = c_.start_rot;
  c_.pos = c_.start_pos;
  c_.history.clear();
  // Turns alternate in sign and grow (+s, -s, +2s, ...) so both bending sides come early.
  const float angle = static_cast<float>((attempt + 1) / 2) * job_.deadlock_step * (attempt % 2 ? 1.0f : -1.0f);
  for (size_t e = 0; e < job_.effectors.size() && attempt > 0; ++e) {
    if (c_.best_residuals[e] <= job_.tolerance) continue;
    const int r = c_.chain_joint[e];
    const IkEffector& eff = job_.effectors[e];
    const Vec3 to_effector = c_.start_pos[eff.joint] - c_.start_pos[r];
    const Vec3 to_target = eff.target_model - c_.start_pos[r];
    Vec3 axis = to_effector.cross(to_target);
    if (axis.squaredNorm() < 1e-10f * std::max(1e-6f, to_effector.squaredNorm() * to_target.squaredNorm()))
      axis = collinear_turn_axis(r, eff.joint, to_effector);
    const Quat turn(Eigen::AngleAxisf(angle, axis.normalized()));
    const int p = sk_.parents[r];
    const Quat rp = p < 0 ? Quat::Identity() : c_.start_rot[p];
    c_.state[r].rotation = (rp.conjugate() * turn * rp * c_.state[r].rotation).normalized();
  }
  // Start inside the limits, so that even an unsolved result respects them.
  bool moved = attempt > 0;
  for (int j : c_.order) {
    const Quat q = constrained(j, c_.state[j].rotation);
    if (q.coeffs() != c_.state[j].rotation.coeffs()) {
      c_.state[j].rotation = q;
      moved = true;
    }
    if (c_.is_base[j]) continue;
    const float len = c_.model_per_local[j] * c_.state[j].translation.norm();
    const float ok = std::clamp(len, c_.len_min[j], c_.len_max[j]);
    if (ok != len) {
      c_.state[j].translation = c_.unit_offset[j] * (ok / c_.model_per_local[j]);
      moved = true;
    }
  }
  if (moved) fk_active();  // else the start FK holds
}

// Effector on the line to its target: turn in the plane of a hinge on the chain, if there is
// one (the only plane it can bend in), else about any perpendicular.
Vec3 FabrikTree::collinear_turn_axis(int chain_joint, int effector, const Vec3& to_effector) const {
  for (int j = sk_.parents[effector]; j >= chain_joint && j >= 0; j = sk_.parents[j]) {
    const JointLimits* l = limit(j);
    if (l && l->hinge) return c_.start_rot[j] * l->hinge_axis.normalized();  // d turns about it: model axis
  }
  return any_perpendicular(to_effector.squaredNorm() > kTiny ? to_effector : Vec3::UnitY());
}

Quat FabrikTree::constrained(int j, const Quat& q_local) const {
  const JointLimits* l = limit(j);
  if (!l || !l->limits_rotation()) return q_local;
  const Quat& rest = sk_.rest_local[j].rotation;
  const Quat d = (rest.conjugate() * q_local).normalized();
  const Quat dc = constrain_rotation(*l, c_.frames[j], d);
  if (dc.coeffs() == d.coeffs()) return q_local;
  return (rest * dc).normalized();
}

// Effectors to the root: each joint moves onto the line to its old place at a bone length from
// its child(ren); a sub-base takes the mean of its children's proposals. A single-child joint
// is then turned about its child so the child's local rotation keeps within its limits.
void FabrikTree::forward() {
  TreeScratch& c = c_;
  straighten_unreachable();
  for (auto k = c.order.size(); k-- > 0;) {
    const int j = c.order[k];
    if (c.straight[j]) continue;
    const int e = c.effector_of[j];
    const int b = kids_begin(j), end = kids_end(j);
    if (e >= 0) {
      c.fwd_pos[j] = job_.effectors[e].target_model;
    } else {
      Vec3 sum = Vec3::Zero();
      for (int i = b; i < end; ++i) {
        const int ch = c.children[i];
        Vec3 d = c.pos[j] - c.fwd_pos[ch];
        float len = d.norm();
        const Vec3 dir = len > 1e-9f ? Vec3(d / len) : Vec3((c.pos[j] - c.pos[ch]).normalized());
        sum += c.fwd_pos[ch] + dir * std::clamp(len, c.len_min[ch], c.len_max[ch]);
      }
      c.fwd_pos[j] = sum / static_cast<float>(end - b);
    }
    c.has_fwd_rot[j] = 0;
    if (!c.rotation_limits) continue;  // forward rotations only serve the limits below
    if (e >= 0 && job_.effectors[e].has_orientation) {
      c.fwd_rot[j] = job_.effectors[e].orientation_model.normalized();
      c.has_fwd_rot[j] = 1;
    } else if (end > b) {
      for (int i = b; i < end; ++i) {
        const int ch = c.children[i];
        c.fit_from[i - b] = (c.pos[ch] - c.pos[j]).normalized();
        c.fit_to[i - b] = (c.fwd_pos[ch] - c.fwd_pos[j]).normalized();
      }
      c.fwd_rot[j] = (turn_towards(end - b) * c.rot[j]).normalized();
      c.has_fwd_rot[j] = 1;
    }
    if (e >= 0 || end - b != 1) continue;
    const int ch = c.children[b];
    if (!c.has_fwd_rot[ch]) continue;
    const Quat q_child = (c.fwd_rot[j].conjugate() * c.fwd_rot[ch]).normalized();
    const Quat q_ok = constrained(ch, q_child);
    if (q_ok.coeffs() == q_child.coeffs()) continue;
    c.fwd_rot[j] = (c.fwd_rot[ch] * q_ok.conjugate()).normalized();
    const float len = (c.fwd_pos[ch] - c.fwd_pos[j]).norm();
    c.fwd_pos[j] =
        c.fwd_pos[ch] - c.fwd_rot[j] * c.model_scale[j].cwiseProduct(c.unit_offset[ch]) * (len / c.model_per_local[ch]);
  }
}

// A lone chain from a fixed base whose target is out of reach: its best pose is the straight
// line towards the target (Aristidou & Lasenby), proposed at once instead of approached.
void FabrikTree::straighten_unreachable() {
  TreeScratch& c = c_;
  for (size_t e = 0; e < job_.effectors.size(); ++e) {
    const int base = c.chain_joint[e];
    const int effector = job_.effectors[e].joint;
    for (int j = effector; j != base; j = sk_.parents[j]) c.straight[j] = 0;
    if (!c.is_base[base] || base == effector || (sk_.parents[base] < 0 && !job_.fixed_root)) continue;
    const Vec3 to_target = job_.effectors[e].target_model - c.pos[base];
    const float distance = to_target.norm();
    if (distance <= c.reach[e]) continue;
    const Vec3 dir = to_target / distance;
    float along = c.reach[e];
    for (int j = effector; j != base; j = sk_.parents[j]) {
      c.fwd_pos[j] = c.pos[base] + dir * along;
      c.straight[j] = 1;
      along -= c.len_max[j];
    }
  }
}

// Root to the effectors: each joint turns by the smallest rotation from its old to its proposed
// child direction(s) (keeping its twist), is constrained, and places its children at a clamped
// bone length. The positions stay exactly those of the local pose.
void FabrikTree::backward() {
  TreeScratch& c = c_;
  for (int j : c.order) {
    const int p = sk_.parents[j];
    const Quat rp = parent_rot(j);
    Transform& t = c.state[j];
    if (c.is_base[j] && p < 0 && !job_.fixed_root) {
      t.translation = c.fwd_pos[j];
      c.pos[j] = t.translation;
    }
    const int e = c.effector_of[j];
    const int b = kids_begin(j), end = kids_end(j);
    Quat q = t.rotation;
    if (e >= 0 && job_.effectors[e].has_orientation) {
      q = rp.conjugate() * job_.effectors[e].orientation_model.normalized();
    } else if (end > b) {
      const Quat r_old = rp * q;
      for (int i = b; i < end; ++i) {
        const int ch = c.children[i];
        c.fit_from[i - b] = (r_old * c.model_scale[j].cwiseProduct(c.unit_offset[ch])).normalized();
        const Vec3 d = c.fwd_pos[ch] - c.pos[j];
        c.fit_to[i - b] = d.squaredNorm() > kTiny ? Vec3(d.normalized()) : c.fit_from[i - b];
      }
      q = rp.conjugate() * turn_towards(end - b) * r_old;
    }
    t.rotation = constrained(j, q.normalized());
    c.rot[j] = (rp * t.rotation).normalized();
    for (int i = b; i < end; ++i) {
      const int ch = c.children[i];
      const float len = std::clamp((c.fwd_pos[ch] - c.pos[j]).norm(), c.len_min[ch], c.len_max[ch]);
      c.state[ch].translation = c.unit_offset[ch] * (len / c.model_per_local[ch]);
      c.pos[ch] = c.pos[j] + c.rot[j] * c.model_scale[j].cwiseProduct(c.state[ch].translation);
    }
  }
}

// Root to the effectors on positions: a joint with one child places it on the line to its
// proposed position at a clamped bone length; one with several turns rigidly (best fit of its
// child directions, as backward()) and places them along its turned offsets.
void FabrikTree::backward_positions() {
  TreeScratch& c = c_;
  for (int j : c.order) {
    if (c.is_base[j] && sk_.parents[j] < 0 && !job_.fixed_root) c.pos[j] = c.fwd_pos[j];
    const int b = kids_begin(j), end = kids_end(j);
    if (end - b == 1) {
      const int ch = c.children[b];
      Vec3 d = c.fwd_pos[ch] - c.pos[j];
      float len = d.norm();
      if (!(len > 1e-9f)) {  // proposal on the joint: keep the child's direction
        d = c.pos[ch] - c.pos[j];
        len = d.norm();
        if (!(len > 1e-9f)) continue;
      }
      c.pos[ch] = c.pos[j] + d * (std::clamp(len, c.len_min[ch], c.len_max[ch]) / len);
    } else if (end > b) {
      const Quat& r_old = c.rot[j];
      for (int i = b; i < end; ++i) {
        const int ch = c.children[i];
        c.fit_from[i - b] = (r_old * c.model_scale[j].cwiseProduct(c.unit_offset[ch])).normalized();
        const Vec3 d = c.fwd_pos[ch] - c.pos[j];
        c.fit_to[i - b] = d.squaredNorm() > kTiny ? Vec3(d.normalized()) : c.fit_from[i - b];
      }
      c.rot[j] = (turn_towards(end - b) * r_old).normalized();
      for (int i = b; i < end; ++i) {
        const int ch = c.children[i];
        const float len = std::clamp((c.fwd_pos[ch] - c.pos[j]).norm(), c.len_min[ch], c.len_max[ch]);
        c.pos[ch] =
            c.pos[j] + c.rot[j] * (c.model_scale[j].cwiseProduct(c.unit_offset[ch]) * (len / c.model_per_local[ch]));
      }
    }
  }
}

// Local pose of the best positions: each one-child joint turns from its input model rotation by
// the smallest rotation from its input to its final bone direction (keeps the input twist), a
// joint with several children takes its tracked rotation, an effector keeps its local rotation.
void FabrikTree::recover_local() {
  TreeScratch& c = c_;
  c.best = c.start;
  for (int j : c.order) {
    const int p = sk_.parents[j];
    const Quat rp = p < 0 ? Quat::Identity() : (c.active[p] ? c.rot[p] : c.start_rot[p]);
    Transform& t = c.best[j];
    if (c.is_base[j] && p < 0 && !job_.fixed_root) t.translation = c.best_pos[j];
    const int b = kids_begin(j), end = kids_end(j);
    Quat r;
    if (end - b == 1) {
      const int ch = c.children[b];
      r = rotation_between(c.start_pos[ch] - c.start_pos[j], c.best_pos[ch] - c.best_pos[j]) * c.start_rot[j];
    } else if (end > b) {
      r = c.best_rot[j];
    } else {
      r = rp * t.rotation;
    }
    r.normalize();
    t.rotation = (rp.conjugate() * r).normalized();
    c.rot[j] = r;
    for (int i = b; i < end; ++i) {
      const int ch = c.children[i];
      c.best[ch].translation = c.unit_offset[ch] * ((c.best_pos[ch] - c.best_pos[j]).norm() / c.model_per_local[ch]);
    }
  }
}

float FabrikTree::measure() {
  float total = 0.0f;
  for (size_t e = 0; e < job_.effectors.size(); ++e) {
    c_.residuals[e] = (c_.pos[job_.effectors[e].joint] - job_.effectors[e].target_model).norm();
    total += c_.residuals[e];
  }
  return total;
}

bool FabrikTree::all_within() const {
  for (float r : c_.residuals)
    if (!(r <= job_.tolerance)) return false;
  return true;
}

// A restart can only help an effector whose target lies in its chain's reach: the shell between
// the shortest reach (the longest bone folded back over all others) and the longest.
bool FabrikTree::any_reachable_unsolved() const {
  for (size_t e = 0; e < job_.effectors.size(); ++e) {
    if (c_.best_residuals[e] <= job_.tolerance) continue;
    int j = job_.effectors[e].joint;
    float reach = 0.0f, fold = 0.0f;
    for (; !c_.is_base[j]; j = sk_.parents[j]) {
      reach += c_.len_max[j];
      fold = std::max(fold, c_.len_min[j] + c_.len_max[j]);
    }
    if (sk_.parents[j] < 0 && !job_.fixed_root) return true;
    const float d = (job_.effectors[e].target_model - c_.start_pos[j]).norm();
    if (d < reach - job_.tolerance && d > fold - reach + job_.tolerance) return true;
  }
  return false;
}

void FabrikTree::keep_best(float total, float& best_total) {
  if (!(total < best_total)) return;
  best_total = total;
  if (c_.positions_only) {
    c_.best_pos = c_.pos;
    c_.best_rot = c_.rot;
  } else {
    c_.best = c_.state;
  }
  c_.best_residuals = c_.residuals;
}

// The output pose and the residuals measured on it (FK by TRS composition, as the core's compose()).
void FabrikTree::finish(FabrikResult& out) {
  if (c_.positions_only) recover_local();
  out.local = c_.best;
  out.model_positions.resize(n_);
  for (int j = 0; j < n_; ++j) {
    const Transform& t = out.local[j];
    const int p = sk_.parents[j];
    if (p < 0) {
      c_.rot[j] = t.rotation;
      out.model_positions[j] = t.translation;
    } else {
      c_.rot[j] = c_.rot[p] * t.rotation;
      out.model_positions[j] = out.model_positions[p] + c_.rot[p] * c_.model_scale[p].cwiseProduct(t.translation);
    }
  }
  out.residuals.resize(job_.effectors.size());
  out.converged = true;
  for (size_t e = 0; e < job_.effectors.size(); ++e) {
    out.residuals[e] = (out.model_positions[job_.effectors[e].joint] - job_.effectors[e].target_model).norm();
    out.converged = out.converged && out.residuals[e] <= job_.tolerance;
  }
}

void FabrikTree::solve(FabrikResult& out) {
  const FabrikSolver& job = job_;
  TreeScratch& c = c_;
  const int max_restarts = static_cast<int>(std::ceil(kTwoPi / job.deadlock_step - 1e-4f)) - 1;
  float best_total = INFINITY;
  out.iterations = 0;
  out.deadlock_restarts = 0;
  for (int attempt = 0;; ++attempt) {
    start_attempt(attempt);
    float total = measure();
    keep_best(total, best_total);
    bool stuck = false;
    for (int it = 0; it < job.max_iterations && !all_within(); ++it) {
      c.history.push_back(total);
      pass();
      ++out.iterations;
      total = measure();
      keep_best(total, best_total);
      const int h = static_cast<int>(c.history.size());
      if (h >= job.deadlock_window && c.history[h - job.deadlock_window] - total < 0.01f * job.tolerance) {
        stuck = !all_within();
        if (stuck) break;
      }
    }
    if (all_within() || !stuck || attempt >= max_restarts || !any_reachable_unsolved()) break;
    ++out.deadlock_restarts;
  }
  finish(out);
}

}  // namespace rigless::ik_detail
