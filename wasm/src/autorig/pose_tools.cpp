#include "pose_tools.h"

#include <algorithm>

namespace rigless::autorig {

namespace {

void blend(const std::vector<Transform>& a, const std::vector<Transform>& b, float u, std::vector<Transform>& out) {
  out.resize(a.size());
  for (size_t j = 0; j < a.size(); ++j) {
    out[j].translation = a[j].translation + u * (b[j].translation - a[j].translation);
    out[j].rotation = a[j].rotation.slerp(u, b[j].rotation).normalized();
    out[j].scale = a[j].scale + u * (b[j].scale - a[j].scale);
  }
}

}  // namespace

void pose_interpolate(const std::vector<Transform>& a, const std::vector<Transform>& b, int count, float frames,
                      std::vector<KeyPose>& out) {
  count = std::max(count, 2);
  out.resize(count);
  for (int k = 0; k < count; ++k) {
    const float u = static_cast<float>(k) / (count - 1);
    out[k].frame = u * frames;
    blend(a, b, u, out[k].local);
  }
}

void sample_key_poses(const std::vector<KeyPose>& keys, float frame, std::vector<Transform>& out) {
  if (keys.empty()) return out.clear();
  if (!(frame > keys.front().frame)) return void(out = keys.front().local);
  for (size_t k = 1; k < keys.size(); ++k)
    if (frame <= keys[k].frame) {
      const float span = keys[k].frame - keys[k - 1].frame;
      return blend(keys[k - 1].local, keys[k].local, span > 0 ? (frame - keys[k - 1].frame) / span : 1.0f, out);
    }
  out = keys.back().local;
}

void pose_fix(std::vector<Transform>& local, int joint, const Quat& rotation_local) {
  if (joint < 0 || joint >= static_cast<int>(local.size())) return;
  local[joint].rotation = (local[joint].rotation * rotation_local).normalized();
}

}  // namespace rigless::autorig
