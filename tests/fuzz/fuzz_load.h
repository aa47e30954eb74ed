// Shared body of the libFuzzer harnesses: bytes through rigless::load_asset under the name that
// picks the format, then (when they load) exported and re-imported, so the exporters see every
// odd asset the importers accept. Errors are values; only a crash, a sanitizer report or a hang
// is a finding.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "io/bvh.h"
#include "io/gltf.h"
#include "io/load.h"
#include "io/obj.h"

inline void fuzz_load(const uint8_t* data, size_t size, const char* file_name) {
  const std::vector<uint8_t> bytes(data, data + size);
  rigless::Asset asset;
  if (!rigless::load_asset(bytes, file_name, {}, asset)) return;
  const int clip = asset.clips.empty() ? -1 : 0;
  std::string text;
  std::vector<uint8_t> glb;
  rigless::Asset again;
  if (asset.skeleton.joint_count() > 0 && clip >= 0 && rigless::export_bvh(asset, clip, text))
    rigless::load_asset(std::vector<uint8_t>(text.begin(), text.end()), "again.bvh", {}, again);
  if (!asset.meshes.empty() && rigless::export_obj(asset, text))
    rigless::load_asset(std::vector<uint8_t>(text.begin(), text.end()), "again.obj", {}, again);
  if (rigless::export_glb(asset, clip, glb)) rigless::load_asset(glb, "again.glb", {}, again);
}
