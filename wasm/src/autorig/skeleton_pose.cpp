#include "skeleton_pose.h"

#include <cmath>

#include "cmu_skeleton.h"

namespace rigless::autorig {

namespace {

// Sign-aligned normalised quaternion mean, good for rotations within ~90 degrees of each other.
Quat mean_rotation(const std::vector<Quat>& qs) {
  if (qs.empty()) return Quat::Identity();
  Eigen::Vector4f sum = Eigen::Vector4f::Zero();
  for (const Quat& q : qs) sum += (q.coeffs().dot(qs[0].coeffs()) < 0 ? -1.0f : 1.0f) * q.coeffs();
  Quat out;
  out.coeffs() = sum;
  return out.coeffs().norm() > 1e-8f ? out.normalized() : qs[0];
}

}  // namespace

PosedSkeleton rest_pose(const AutoRig& rig) {
  PosedSkeleton out;
  out.joints_model = rig.joints_model;
  out.tips_model = rig.tips_model;
  out.rotations_model.assign(rig.joints_model.size(), Quat::Identity());
  out.local = rig.skeleton.rest_local;
  return out;
}

Status SkeletonPoseJob::validate() const {
  if (!rig || rig->skeleton.joint_count() == 0)
    return Status::error("no rest skeleton to pose (run Skeleton Rest first)");
  if (static_cast<int>(positions.size()) != rig->body.input_vertex_count)
    return Status::error("the posed mesh has " + std::to_string(positions.size()) + " vertices, the rest mesh " +
                         std::to_string(rig->body.input_vertex_count) +
                         ": the posed mesh must have the rest mesh's topology");
  for (size_t i = 0; i < positions.size(); ++i)
    if (rig->body.weld[i] != kUnused && !positions[i].allFinite())
      return Status::error("posed vertex " + std::to_string(i) + " is not finite");
  return Status::success();
}

Status SkeletonPoseJob::run(PosedSkeleton& out) const {
  Status s = validate();
  if (!s) return s;
  const AutoRig& r = *rig;
  std::vector<Vec3> posed;
  welded_positions(r.body, positions, posed);
  // Rigid motion of every ring.
  const size_t nr = r.rings.size();
  std::vector<Vec3> c_rest(nr), c_posed(nr), a, b;
  std::vector<Quat> rot(nr);
  for (size_t k = 0; k < nr; ++k) {
    ring_points(r.rings[k].ring, r.body.positions, a);
    ring_points(r.rings[k].ring, posed, b);
    c_rest[k] = ring_centroid(a);
    c_posed[k] = ring_centroid(b);
    rot[k] = ring_rotation(a, b);
  }
  auto carry = [&](const std::vector<int>& rings, const Vec3& p) {
    Vec3 sum = Vec3::Zero();
    for (int k : rings) sum += c_posed[k] + rot[k] * (p - c_rest[k]);
    return Vec3(sum / static_cast<float>(rings.size()));
  };
  const int J = r.skeleton.joint_count();
  out.joints_model.resize(J);
  out.tips_model.resize(J);
  out.rotations_model.resize(J);
  for (int j = 0; j < J; ++j) out.joints_model[j] = carry(r.anchor_rings[j], r.joints_model[j]);
  for (int j = 0; j < J; ++j) {
    const int child = cmu_bone_child(j);
    out.tips_model[j] = child >= 0 ? out.joints_model[child] : carry(r.anchor_rings[j], r.tips_model[j]);
    std::vector<Quat> qs;
    for (int k : r.twist_rings[j]) qs.push_back(rot[k]);
    Quat q = mean_rotation(qs);
    const Vec3 bone_rest = r.tips_model[j] - r.joints_model[j], bone_posed = out.tips_model[j] - out.joints_model[j];
    if (bone_rest.norm() > 1e-4f * r.frame.height && bone_posed.norm() > 1e-4f * r.frame.height)
      q = (Quat::FromTwoVectors(q * bone_rest, bone_posed) * q).normalized();
    out.rotations_model[j] = q;
  }
  out.local.resize(J);
  for (int j = 0; j < J; ++j) {
    const int p = r.skeleton.parents[j];
    Transform& t = out.local[j];
    if (p < 0) {
      t.rotation = out.rotations_model[j];
      t.translation = out.joints_model[j];
    } else {
      const Quat inv = out.rotations_model[p].conjugate();
      t.rotation = (inv * out.rotations_model[j]).normalized();
      t.translation = inv * (out.joints_model[j] - out.joints_model[p]);
    }
  }
  return Status::success();
}

}  // namespace rigless::autorig
