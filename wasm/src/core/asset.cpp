#include "asset.h"

namespace rigless {

Status Asset::validate() const {
  if (skeleton.joint_count() > 0) {
    Status s = skeleton.validate();
    if (!s) return s;
  }
  for (const Clip& c : clips) {
    Status s = c.validate(skeleton);
    if (!s) return s;
    for (const MorphWeights& w : c.morph_weights)
      if (w.mesh >= static_cast<int>(meshes.size()) ||
          w.target_count != static_cast<int>(meshes[w.mesh].morph_targets.size()))
        return Status::error("clip '" + c.name + "' morph weights: mesh " + std::to_string(w.mesh) +
                             " does not exist or has another number of morph targets");
  }
  for (const Mesh& m : meshes) {
    Status s = m.validate(skeleton.joint_count());
    if (!s) return s;
  }
  if (skeleton.joint_count() == 0 && meshes.empty()) return Status::error("file holds neither a skeleton nor a mesh");
  return Status::success();
}

}  // namespace rigless
