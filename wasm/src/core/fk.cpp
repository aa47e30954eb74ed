#include "fk.h"

#include <algorithm>

namespace rigless {

void local_to_model(const Transform* local, const int* parents, int joints, Mat4* out_model) {
  for (int j = 0; j < joints; ++j) {
    const Transform& t = local[j];
    // The local matrix's columns (T * R * S), as Transform::matrix() gives them.
    const Eigen::Matrix3f r = t.rotation.toRotationMatrix();
    Mat4& out = out_model[j];
    const int p = parents[j];
    if (p < 0) {
      out.block<3, 3>(0, 0) = r * t.scale.asDiagonal();
      out.block<3, 1>(0, 3) = t.translation;
      out.row(3) << 0.0f, 0.0f, 0.0f, 1.0f;
      continue;
    }
    // parent * local, column by column over the parent's four-float columns (one SIMD vector
    // each); the local matrix's last row is (0, 0, 0, 1), so the terms it zeroes are left out
    // and the sums keep the order of the full product.
    const Mat4& m = out_model[p];
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3f k = r.col(c) * t.scale[c];
      out.col(c) = m.col(0) * k[0] + m.col(1) * k[1] + m.col(2) * k[2];
    }
    out.col(3) = m.col(0) * t.translation[0] + m.col(1) * t.translation[1] + m.col(2) * t.translation[2] + m.col(3);
  }
}

void local_to_model(const Skeleton& skeleton, const std::vector<Transform>& local, std::vector<Mat4>& out_model) {
  out_model.resize(skeleton.joint_count());
  local_to_model(local.data(), skeleton.parents.data(), skeleton.joint_count(), out_model.data());
}

void model_positions(const Skeleton& skeleton, const Clip& clip, float frame, std::vector<Vec3>& out_positions) {
  std::vector<Transform> local;
  std::vector<Mat4> model;
  clip.sample(frame, local);
  local_to_model(skeleton, local, model);
  out_positions.resize(model.size());
  for (size_t j = 0; j < model.size(); ++j) out_positions[j] = model[j].block<3, 1>(0, 3);
}

Quat rotation_of(const Mat4& model) { return Quat(model.block<3, 3>(0, 0).colwise().normalized().eval()).normalized(); }

void set_model_rotation(const Skeleton& skeleton, const std::vector<Mat4>& model, int joint, const Quat& want,
                        std::vector<Transform>& local) {
  const int p = skeleton.parents[joint];
  const Quat parent = p < 0 ? Quat::Identity() : rotation_of(model[p]);
  local[joint].rotation = (parent.inverse() * want).normalized();
}

float rest_height(const Skeleton& skeleton) {
  std::vector<Mat4> model;
  local_to_model(skeleton, skeleton.rest_local, model);
  if (model.empty()) return 0.0f;
  float lo = model[0](1, 3), hi = lo;
  for (const Mat4& m : model) {
    lo = std::min(lo, m(1, 3));
    hi = std::max(hi, m(1, 3));
  }
  return hi - lo;
}

}  // namespace rigless
