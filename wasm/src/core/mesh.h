// Triangle mesh with optional normals, UVs, skin and morph targets.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "status.h"
#include "transform.h"

namespace rigless {

struct MorphTarget {
  std::string name;
  std::vector<Vec3> position_deltas;  // #V offsets from the base positions
};

struct Mesh {
  std::string name;
  std::vector<Vec3> positions;                  // #V, model space
  std::vector<std::array<uint32_t, 3>> triangles;  // #F counter-clockwise vertex indices
  std::vector<Vec3> normals;                    // #V or empty
  std::vector<Eigen::Vector2f> uvs;             // #V or empty
  // Skin: 4 influences per vertex, joint indices into the asset's skeleton; empty if unskinned.
  std::vector<std::array<uint16_t, 4>> skin_joints;
  std::vector<std::array<float, 4>> skin_weights;
  std::vector<Mat4> inverse_bind;               // #J (skeleton joints) or empty, model space
  std::vector<MorphTarget> morph_targets;

  int vertex_count() const { return static_cast<int>(positions.size()); }
  int triangle_count() const { return static_cast<int>(triangles.size()); }
  bool skinned() const { return !skin_joints.empty(); }

  // Checks sizes, index ranges and finite values; names the first offending element.
  Status validate(int skeleton_joint_count) const;
};

}  // namespace rigless
