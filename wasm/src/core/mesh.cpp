#include "mesh.h"

namespace rigless {

Status Mesh::validate(int skeleton_joint_count) const {
  const size_t nv = positions.size();
  const std::string who = "mesh '" + name + "'";
  for (size_t i = 0; i < nv; ++i)
    if (!positions[i].allFinite()) return Status::error(who + " vertex " + std::to_string(i) + " is not finite");
  for (size_t f = 0; f < triangles.size(); ++f)
    for (uint32_t v : triangles[f])
      if (v >= nv)
        return Status::error(who + " triangle " + std::to_string(f) + " uses vertex " + std::to_string(v) + " of " +
                             std::to_string(nv));
  if (!normals.empty() && normals.size() != nv)
    return Status::error(who + " has a normal count unlike its vertex count");
  if (!uvs.empty() && uvs.size() != nv) return Status::error(who + " has a UV count unlike its vertex count");
  if (!skin_joints.empty()) {
    if (skin_joints.size() != nv || skin_weights.size() != nv)
      return Status::error(who + " has skin arrays unlike its vertex count");
    for (size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 4; ++k)
        if (skin_weights[i][k] != 0.0f && skin_joints[i][k] >= skeleton_joint_count)
          return Status::error(who + " vertex " + std::to_string(i) + " is skinned to missing joint " +
                               std::to_string(skin_joints[i][k]));
  }
  for (const MorphTarget& t : morph_targets)
    if (t.position_deltas.size() != nv) return Status::error(who + " morph target '" + t.name + "' has the wrong size");
  return Status::success();
}

}  // namespace rigless
