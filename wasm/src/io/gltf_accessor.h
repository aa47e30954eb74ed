// Bounds-checked reading of glTF accessors (any component type, byteStride, normalized
// integers, sparse substitution) into plain arrays; errors name the accessor.
#pragma once
#include <tiny_gltf.h>

#include <vector>

#include "../core/status.h"

namespace rigless {

// Reads accessor `index` as #count by #components values (row-major, out.size() = count *
// components). Normalized integers map to [0,1] / [-1,1]; others keep their integer value.
// `components` must match the accessor type (e.g. 3 for VEC3); 0 accepts any and returns it.
// Non-finite values are an error.
Status read_accessor(const tinygltf::Model& model, int index, int& components, std::vector<double>& out);

// Same, requiring exactly `components` components per element.
Status read_accessor(const tinygltf::Model& model, int index, int components, std::vector<double>& out,
                     const char* what);

}  // namespace rigless
