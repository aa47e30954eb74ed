// Parameters of the terrain adaptation. Their one definition (name, C++ field, default, range,
// unit, help) is the table wasm/js/params/terrain.mjs: scripts/gen_params.mjs generates from it
// struct TerrainParams and RIGLESS_TERRAIN_PARAMS, the list the bindings convert JS objects with
// and TerrainAdaptJob::validate checks ranges with.
#pragma once

#include "../core/transform.h"

namespace rigless {

// Where the capture floor's level comes from (its tilt is always fitted to the contacts).
enum class FloorLevel {
  file,      // y = 0 through the file's origin: the ground the capture stood on
  contacts,  // the lowest foot point's contact level: clips exported with an offset root
  height,    // floor_height metres
};

}  // namespace rigless

#include "rigless/terrain_params_table.h"  // struct TerrainParams, RIGLESS_TERRAIN_PARAMS(X)
