// Pixar USD stages (.usda text, .usdc crate, .usdz package) through TinyUSDZ: the first UsdSkel
// Skeleton with its SkelAnimations as clips, and every Mesh (skinned, with blend shapes, or a
// point cache of time-sampled points).
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "../core/asset.h"

namespace rigless {

// The stage's upAxis (Y or Z) and metersPerUnit (USD's fallback, 0.01, when unauthored) are
// converted to metres, +Y up, with a note; prim transforms are baked into the model space.
// Skeleton: joints in the stage's order (parents first), names from jointNames (else the joint
// paths' last element), rest from restTransforms (else from bindTransforms). Clips: the bound
// SkelAnimation first, then the others whose joints the skeleton has, one frame per time code
// from the first sample to the last, at timeCodesPerSecond. Meshes in model space: skinned ones
// (skel:jointIndices / jointWeights, geomBindTransform) carry the bind pose, blend shapes become
// morph targets animated by the clips; a mesh with time-sampled points becomes its first
// sample plus one morph target per later time code, played by a clip named after the mesh.
// Lenient as the other importers: what loses no geometry is dropped with a note; a bad index,
// a non-finite value or an unreadable file is refused with one line.
struct UsdImportOptions {
  float unit_scale = 0.0f;  // metres per stage unit, replacing metersPerUnit; 0 = the stage's
  // Other layers by file name ("anim.usda") for the stage's sublayers, references and payloads;
  // a .usdz package's own files are found without them.
  std::map<std::string, std::vector<uint8_t>> layers;
};
Status import_usd(const std::vector<uint8_t>& bytes, const std::string& file_name, const UsdImportOptions& options,
                  Asset& out);

// True for USDA text ("#usda"), USDC crate ("PXR-USDC") and a zip package whose first file is one.
bool looks_like_usd(const std::vector<uint8_t>& bytes);

}  // namespace rigless
