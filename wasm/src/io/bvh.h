// BVH motion capture: import (any rotation channel order, End Sites, position channels on any
// joint, several roots, unit detection) and export.
//
// Conventions of the file format as we read and write it:
// - A joint's local transform is T(OFFSET + position channels) * R, with R the product of its
//   rotation channels in the listed order, in degrees ("Zrotation Xrotation Yrotation" is
//   Rz * Rx * Ry). Position channels add to the OFFSET, as three.js's BVHLoader reads them.
// - BVH is Y-up and right-handed like glTF, so no axis change is made.
#pragma once
#include <string>

#include "../core/asset.h"

namespace rigless {

struct BvhImportOptions {
  float unit_scale = 0.0f;  // metres per file unit; 0 = detect from the figure's height (units.h)
};

// End Sites become leaf joints named "<parent>_end". The rest pose is the OFFSETs with no
// rotation; one clip named "motion". Errors name the line ("line 12: ...").
Status import_bvh(const std::string& text, const BvhImportOptions& options, Asset& out);

// Writes one clip of the asset in metres: OFFSETs are the rest translations, rotations the full
// local rotations (rest rotations baked in), channels "Zrotation Xrotation Yrotation", positions
// on the roots and on every joint whose translation is animated. A leaf named "<parent>_end" is
// written as an End Site. Joint scale, which BVH cannot carry, is baked into the offsets and
// rotations so that world joint positions are kept. An asset without clips is written as one
// frame of its rest pose.
Status export_bvh(const Asset& asset, int clip_index, std::string& out_text);

}  // namespace rigless
