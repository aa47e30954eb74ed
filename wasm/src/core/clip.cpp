#include "clip.h"

#include <algorithm>
#include <cmath>

namespace rigless {

void Clip::sample(float frame, std::vector<Transform>& out_local) const {
  out_local.resize(joint_count);
  if (frame_count == 0) return;
  if (!(frame >= 0.0f)) frame = 0.0f;  // also catches NaN
  const float last = static_cast<float>(frame_count - 1);
  frame = std::min(frame, last);
  const int f0 = static_cast<int>(std::floor(frame));
  const int f1 = std::min(f0 + 1, frame_count - 1);
  const float u = frame - static_cast<float>(f0);
  for (int j = 0; j < joint_count; ++j) {
    const Transform& a = at(f0, j);
    const Transform& b = at(f1, j);
    Transform& o = out_local[j];
    if (u == 0.0f) {
      o = a;
      continue;
    }
    o.translation = a.translation + u * (b.translation - a.translation);
    o.scale = a.scale + u * (b.scale - a.scale);
    o.rotation = a.rotation.slerp(u, b.rotation);  // Eigen's slerp takes the shortest path
  }
}

Status Clip::validate(const Skeleton& skeleton) const {
  if (joint_count != skeleton.joint_count())
    return Status::error("clip '" + name + "' animates " + std::to_string(joint_count) + " joints, skeleton has " +
                         std::to_string(skeleton.joint_count()));
  if (!(fps > 0.0f) || !std::isfinite(fps)) return Status::error("clip '" + name + "' has invalid fps");
  if (local.size() != static_cast<size_t>(frame_count) * joint_count)
    return Status::error("clip '" + name + "' has the wrong number of samples");
  for (size_t i = 0; i < local.size(); ++i) {
    const Transform& t = local[i];
    if (!t.translation.allFinite() || !t.rotation.coeffs().allFinite() || !t.scale.allFinite())
      return Status::error("clip '" + name + "' frame " + std::to_string(i / joint_count) + " joint '" +
                           skeleton.names[i % joint_count] + "' has a non-finite value");
  }
  for (const MorphWeights& w : morph_weights) {
    const std::string what = "clip '" + name + "' morph weights of mesh " + std::to_string(w.mesh);
    if (w.mesh < 0 || w.target_count < 0) return Status::error(what + ": invalid mesh or target count");
    if (w.weights.size() != static_cast<size_t>(frame_count) * w.target_count)
      return Status::error(what + ": " + std::to_string(w.weights.size()) + " weights for " +
                           std::to_string(frame_count) + " frames x " + std::to_string(w.target_count) + " targets");
    for (size_t i = 0; i < w.weights.size(); ++i)
      if (!std::isfinite(w.weights[i]))
        return Status::error(what + ": frame " + std::to_string(i / w.target_count) + " has a non-finite weight");
  }
  return Status::success();
}

}  // namespace rigless
