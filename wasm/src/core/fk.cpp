#include "fk.h"

#include <algorithm>

namespace rigless {

void local_to_model(const Skeleton& skeleton, const std::vector<Transform>& local, std::vector<Mat4>& out_model) {
  const int n = skeleton.joint_count();
  out_model.resize(n);
  for (int j = 0; j < n; ++j) {
    const Mat4 m = local[j].matrix();
    const int p = skeleton.parents[j];
    out_model[j] = p < 0 ? m : Mat4(out_model[p] * m);
  }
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
