// What an importer returns: a skeleton with its clips, and meshes (either may be empty), plus
// notes on what the importer converted (units, axes, dropped features) for the user.
#pragma once
#include <string>
#include <vector>

#include "clip.h"
#include "mesh.h"
#include "skeleton.h"

namespace rigless {

struct Asset {
  std::string source_format;  // "bvh", "fbx", "gltf", "glb", "obj", "sample"
  Skeleton skeleton;
  std::vector<Clip> clips;
  std::vector<Mesh> meshes;
  float unit_scale = 1.0f;          // metres per source unit that the importer applied
  std::vector<std::string> notes;   // human-readable conversion notes

  Status validate() const;
};

}  // namespace rigless
