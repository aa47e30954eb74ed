// A clip evaluated once: model-space matrices of every joint on every frame, and the tracks of
// foot points the terrain stages read.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "../core/clip.h"
#include "../core/fk.h"
#include "../core/skeleton.h"
#include "feet.h"

namespace rigless {

struct ClipMotion {
  int frames = 0, joints = 0;
  float fps = 30.0f;
  std::vector<Mat4> model;  // #frames*#J, index frame * joints + joint

  const Mat4& at(int frame, int joint) const { return model[static_cast<size_t>(frame) * joints + joint]; }
  Vec3 position(int frame, int joint) const { return at(frame, joint).block<3, 1>(0, 3); }
  Quat rotation(int frame, int joint) const { return rotation_of(at(frame, joint)); }
  Vec3 point(int frame, const FootPoint& p) const {
    return (at(frame, p.joint) * p.offset_local.homogeneous()).head<3>();
  }
};

void evaluate_motion(const Skeleton& skeleton, const Clip& clip, ClipMotion& out);

// #frames positions of one foot point.
std::vector<Vec3> point_track(const ClipMotion& motion, const FootPoint& point);

// #frames speeds (m/s) by central differences (one-sided at the ends of [first, #frames)).
std::vector<float> track_speed(const std::vector<Vec3>& track, float fps, int first, bool horizontal_only);

// Inclusive frame runs from `first` on in which speed stays under `below` for more than
// `longer_than` frames: each is a contact of the point for the drift measure (0.15 m/s, 5 frames).
std::vector<std::pair<int, int>> slow_stretches(const std::vector<float>& speed, int first, float below,
                                                int longer_than);

// The contact rule for drift: a point slower than this horizontally for more than this many frames.
constexpr float kSlowSpeed = 0.15f;
constexpr int kSlowLongerThan = 5;

// #frames flags, 1 inside the slow stretches of one foot point's horizontal track (that rule).
std::vector<uint8_t> slow_frames(const ClipMotion& motion, const FootPoint& point, int first);

}  // namespace rigless
