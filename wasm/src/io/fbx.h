// Autodesk FBX (binary and ASCII, 6.1 and 7.x) through ufbx: skeleton, every animation stack as a
// clip, meshes with normals, UVs, skins and blend shapes.
#pragma once
#include <cstdint>
#include <vector>

#include "../core/asset.h"

namespace rigless {

// ufbx converts the file's units (UnitScaleFactor) and axes to metres, +Y up, right-handed, into
// the geometry; out.notes says from what. Skeleton = the skin clusters' bones, the bone nodes and
// (without a skin) the animated nodes, with their ancestors, parents first, names as in the file.
// Each animation stack is a clip sampled at the scene's frame rate from its start to its stop
// time. One Mesh per mesh node in model space; skinned ones carry their clusters' bind matrices,
// unskinned ones are bound rigidly to the joint above them. Blend-shape channels become morph
// targets, their animated weights morph weights of each clip. Errors are one line.
struct FbxImportOptions {
  float unit_scale = 0.0f;  // metres per file unit, replacing the file's UnitScaleFactor; 0 = the file's
};
Status import_fbx(const std::vector<uint8_t>& bytes, const FbxImportOptions& options, Asset& out);

}  // namespace rigless
