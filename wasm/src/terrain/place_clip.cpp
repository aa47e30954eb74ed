#include "place_clip.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "../core/limits.h"
#include "feet.h"
#include "in_place.h"
#include "motion.h"
#include "capture_floor.h"

namespace rigless {

Status PlaceClipJob::validate() const {
  if (!input) return Status::error("place: no input clip");
  if (clip_index < 0 || clip_index >= static_cast<int>(input->clips.size()))
    return Status::error("place: the input has no clip " + std::to_string(clip_index));
  if (!std::isfinite(x) || !std::isfinite(z) || std::fabs(x) > 1e6f || std::fabs(z) > 1e6f)
    return Status::error("place: position must be finite metres within 1e6");
  if (!std::isfinite(heading_degrees)) return Status::error("place: heading must be a finite number of degrees");
  const Clip& c = input->clips[clip_index];
  if (c.frame_count < 3) return Status::error("place: clip '" + c.name + "' has fewer than 3 frames");
  if (offset < 0) return Status::error("place: offset must be >= 0 frames");
  if (frames != -1 && frames < 3) return Status::error("place: frames must be >= 3 (or -1 for input frames + offset)");
  const uint64_t n = frames < 0 ? static_cast<uint64_t>(c.frame_count) + offset : static_cast<uint64_t>(frames);
  Status s = limits::check("place: output frames", n, limits::kFrames);
  if (s) s = limits::check("place: output frames x joints", n * c.joint_count, limits::kClipTransforms);
  return s;
}

Status PlaceClipJob::run(Clip& out, PlaceClipReport& report) const {
  Status s = validate();
  if (!s) return s;
  const Skeleton& sk = input->skeleton;
  const Clip& in = input->clips[clip_index];
  FootMap feet;
  s = map_feet(sk, {}, feet);
  if (!s) return s;
  ClipMotion motion;
  evaluate_motion(sk, in, motion);
  const int n = in.frame_count;
  const int first = first_analysed_frame(motion, feet.hip);
  std::vector<Vec3> hip(n);
  for (int f = 0; f < n; ++f) hip[f] = motion.position(f, feet.hip);

  report = PlaceClipReport{};
  report.first_frame = first;
  report.start_input = hip[first];
  Vec3 dir = hip.back() - hip[first];
  dir.y() = 0.0f;
  if (dir.norm() < 0.2f) {
    std::vector<std::vector<Vec3>> tracks;
    for (const Leg& leg : feet.legs)
      for (const FootPoint& p : leg.points) tracks.push_back(point_track(motion, p));
    dir = in_place_velocity(tracks, hip, first, in.fps, feet.legs[0].length);
    report.in_place = dir.norm() >= 1e-6f;
  }
  if (dir.norm() < 1e-6f) dir = Vec3::UnitZ();
  constexpr float kDegrees = 180.0f / static_cast<float>(M_PI);
  report.heading_input = std::atan2(dir.x(), dir.z()) * kDegrees;

  // Model = world for roots: M' = T(position) R T(-start) M, applied to every root joint.
  const Quat turn(Eigen::AngleAxisf((heading_degrees - report.heading_input) / kDegrees, Vec3::UnitY()));
  const Vec3 start(hip[first].x(), 0.0f, hip[first].z()), target(x, 0.0f, z);
  const int out_frames = frames < 0 ? n + offset : frames;
  auto source = [&](int g) { return std::min(g < first ? g : std::max(first, g - offset), n - 1); };
  out = Clip{};
  out.name = in.name;
  out.fps = in.fps;
  out.resize(out_frames, in.joint_count);
  for (int g = 0; g < out_frames; ++g) {
    const int f = source(g);
    for (int j = 0; j < in.joint_count; ++j) {
      Transform t = in.at(f, j);
      if (sk.parents[j] < 0) {
        t.translation = turn * (t.translation - start) + target;
        t.rotation = (turn * t.rotation).normalized();
      }
      out.at(g, j) = t;
    }
  }
  for (const MorphWeights& w : in.morph_weights) {
    MorphWeights o = w;
    o.weights.resize(static_cast<size_t>(out_frames) * w.target_count);
    for (int g = 0; g < out_frames; ++g)
      std::copy_n(w.weights.begin() + static_cast<size_t>(source(g)) * w.target_count, w.target_count,
                  o.weights.begin() + static_cast<size_t>(g) * w.target_count);
    out.morph_weights.push_back(std::move(o));
  }
  return Status::success();
}

}  // namespace rigless
