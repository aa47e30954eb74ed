// Format detection and dispatch: bytes plus a file name in, Asset out.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "../core/asset.h"

namespace rigless {

struct LoadOptions {
  float unit_scale = 0.0f;  // metres per file unit for formats without units (BVH, OBJ), or replacing
  // FBX's UnitScaleFactor or USD's metersPerUnit; 0 = detect (BVH, OBJ) or the file's (FBX)
};

// Chooses the format from the content (GLB, FBX and USD magic, JSON, HIERARCHY, "; FBX") and the
// extension; validates the result.
Status load_asset(const std::vector<uint8_t>& bytes, const std::string& file_name, const LoadOptions& options,
                  Asset& out);

// "bvh", "fbx", "glb", "gltf", "obj", "usd" or "" when unknown.
std::string detect_format(const std::vector<uint8_t>& bytes, const std::string& file_name);

}  // namespace rigless
