// The documented input limits, in one place: importers refuse anything beyond them right after
// reading a header or an accessor count, before allocating, so a hostile or corrupt file fails
// instantly with a message instead of exhausting memory. Exposed to JS (coreLimits, in
// wasm/bindings/diagnostics_bindings.cpp) so the CLI and the page check the same numbers.
#pragma once
#include <cstdint>
#include <string>

#include "status.h"

namespace rigless {
namespace limits {

constexpr uint64_t kFileBytes = 512ull * 1024 * 1024;  // one input file
constexpr uint64_t kVertices = 10'000'000;              // per mesh
constexpr uint64_t kTriangles = 20'000'000;             // per mesh
constexpr uint64_t kFrames = 1'000'000;                 // per clip (2.3 h at 120 fps)
constexpr uint64_t kJoints = 4096;                      // per skeleton
constexpr uint64_t kClipTransforms = 10'000'000;        // frames x joints of one clip (400 MB)
constexpr uint64_t kAccessorElements = 3 * kTriangles;  // any one glTF accessor (indices are the longest)
constexpr uint64_t kLinkChars = 8192;                   // a share link's hash

// Success when count <= limit, else "<what>: <count> is over the limit of <limit>".
inline Status check(const std::string& what, uint64_t count, uint64_t limit) {
  if (count <= limit) return Status::success();
  return Status::error(what + ": " + std::to_string(count) + " is over the limit of " + std::to_string(limit));
}

}  // namespace limits
}  // namespace rigless
