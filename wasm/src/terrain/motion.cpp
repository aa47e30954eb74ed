#include "motion.h"

#include <algorithm>

#include "../core/fk.h"

namespace rigless {

void evaluate_motion(const Skeleton& skeleton, const Clip& clip, ClipMotion& out) {
  out.frames = clip.frame_count;
  out.joints = skeleton.joint_count();
  out.fps = clip.fps;
  out.model.resize(static_cast<size_t>(out.frames) * out.joints);
  for (int f = 0; f < out.frames; ++f)
    local_to_model(clip.local.data() + static_cast<size_t>(f) * clip.joint_count, skeleton.parents.data(), out.joints,
                   out.model.data() + static_cast<size_t>(f) * out.joints);
}

std::vector<Vec3> point_track(const ClipMotion& motion, const FootPoint& point) {
  std::vector<Vec3> out(motion.frames);
  for (int f = 0; f < motion.frames; ++f) out[f] = motion.point(f, point);
  return out;
}

std::vector<float> track_speed(const std::vector<Vec3>& track, float fps, int first, bool horizontal_only) {
  const int n = static_cast<int>(track.size());
  std::vector<float> out(n, 0.0f);
  for (int f = first; f < n; ++f) {
    const int a = std::max(first, f - 1), b = std::min(n - 1, f + 1);
    if (b <= a) continue;
    Vec3 d = track[b] - track[a];
    if (horizontal_only) d.y() = 0.0f;
    out[f] = d.norm() * fps / static_cast<float>(b - a);
  }
  return out;
}

std::vector<std::pair<int, int>> slow_stretches(const std::vector<float>& speed, int first, float below,
                                                int longer_than) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(speed.size());
  for (int f = std::max(0, first); f < n;) {
    if (speed[f] >= below) {
      ++f;
      continue;
    }
    int e = f;
    while (e + 1 < n && speed[e + 1] < below) ++e;
    if (e - f + 1 > longer_than) out.push_back({f, e});
    f = e + 1;
  }
  return out;
}

std::vector<uint8_t> slow_frames(const ClipMotion& motion, const FootPoint& point, int first) {
  std::vector<uint8_t> out(motion.frames, 0);
  for (const auto& [a, b] : slow_stretches(track_speed(point_track(motion, point), motion.fps, first, true), first,
                                           kSlowSpeed, kSlowLongerThan))
    std::fill(out.begin() + a, out.begin() + b + 1, 1);
  return out;
}

}  // namespace rigless
