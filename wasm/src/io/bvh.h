// BVH motion capture: import (any rotation channel order, End Sites, position channels on any
// joint, unit detection) and export.
#pragma once
#include <string>

#include "../core/asset.h"

namespace rigless {

struct BvhImportOptions {
  float unit_scale = 0.0f;  // metres per file unit; 0 = detect from the figure's height
};

// End Sites become leaf joints named "<parent>_end" (export writes them back as End Sites).
Status import_bvh(const std::string& text, const BvhImportOptions& options, Asset& out);

// Writes one clip of the asset (metres, ZXY rotation channels, positions on the root).
Status export_bvh(const Asset& asset, int clip_index, std::string& out_text);

}  // namespace rigless
