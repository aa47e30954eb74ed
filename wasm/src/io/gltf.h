// glTF 2.0 / GLB through tinygltf: skins, animations (LINEAR, STEP, CUBICSPLINE), meshes with
// skin weights and morph targets.
#pragma once
#include <cstdint>
#include <vector>

#include "../core/asset.h"

namespace rigless {

// Accepts GLB (binary) or glTF JSON with embedded (data URI) buffers; external files are refused
// by name. Skeleton = every skin's joints plus their ancestor nodes (or, without a skin, the
// animated nodes and their ancestors), parents first, names as in the file. Each animation is
// sampled on one frame grid (its key rate when keys are uniform, else about 30 fps). One Mesh
// per mesh node; unskinned nodes are baked to model space. Conversions are listed in out.notes;
// errors name the accessor / mesh / node at fault.
Status import_gltf(const std::vector<uint8_t>& bytes, Asset& out);

// GLB with the skeleton as a node hierarchy (rest TRS) and a skin over it, every clip as an
// animation (clip_index -1) or just one (time = frame / fps), and the meshes (skinned with their
// inverse bind matrices, or the rest pose's when they have none). Passes the Khronos validator.
Status export_glb(const Asset& asset, int clip_index, std::vector<uint8_t>& out);

}  // namespace rigless
