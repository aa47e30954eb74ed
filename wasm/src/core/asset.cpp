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
  }
  for (const Mesh& m : meshes) {
    Status s = m.validate(skeleton.joint_count());
    if (!s) return s;
  }
  if (skeleton.joint_count() == 0 && meshes.empty()) return Status::error("file holds neither a skeleton nor a mesh");
  return Status::success();
}

}  // namespace rigless
