// glTF 2.0 / GLB through tinygltf: skins, animations (LINEAR, STEP, CUBICSPLINE), meshes with
// skin weights and morph targets.
#pragma once
#include <cstdint>
#include <vector>

#include "../core/asset.h"

namespace rigless {

// Accepts GLB (binary) or glTF JSON with embedded (data URI) buffers.
Status import_gltf(const std::vector<uint8_t>& bytes, Asset& out);

// GLB with the skeleton as a node hierarchy, every clip as an animation (clip_index -1) or just
// one, and the meshes (skinned to the skeleton when they carry skin weights).
Status export_glb(const Asset& asset, int clip_index, std::vector<uint8_t>& out);

}  // namespace rigless
