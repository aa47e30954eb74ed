// Baked animation: one local TRS per joint per frame. Root motion is kept in the root's
// translation channel.
#pragma once
#include <string>
#include <vector>

#include "skeleton.h"

namespace rigless {

// Morph-target weights of one mesh, keyed on the clip's frames (glTF "weights" channel).
struct MorphWeights {
  int mesh = -1;                // index into Asset::meshes
  int target_count = 0;         // = that mesh's morph_targets.size()
  std::vector<float> weights;   // #frames*#targets, index frame * target_count + target
};

struct Clip {
  std::string name;
  float fps = 30.0f;
  int frame_count = 0;
  int joint_count = 0;
  // #frames*#J, index frame * joint_count + joint; local (relative to parent) transforms.
  std::vector<Transform> local;
  // Morph weights per animated mesh, on the same frames; empty when no mesh is morphed.
  std::vector<MorphWeights> morph_weights;

  float duration() const { return frame_count > 1 ? (frame_count - 1) / fps : 0.0f; }
  Transform& at(int frame, int joint) { return local[static_cast<size_t>(frame) * joint_count + joint]; }
  const Transform& at(int frame, int joint) const { return local[static_cast<size_t>(frame) * joint_count + joint]; }
  // Every per-frame array follows the new frame count; values are reset (identity, weight 0).
  void resize(int frames, int joints) {
    frame_count = frames;
    joint_count = joints;
    local.assign(static_cast<size_t>(frames) * joints, Transform{});
    for (MorphWeights& w : morph_weights) w.weights.assign(static_cast<size_t>(frames) * w.target_count, 0.0f);
  }

  // Local pose at a fractional frame (clamped to the clip): lerp translation/scale, slerp rotation.
  void sample(float frame, std::vector<Transform>& out_local) const;

  // Sizes and finite values; Asset::validate checks morph_weights against the meshes.
  Status validate(const Skeleton& skeleton) const;
};

}  // namespace rigless
