// USD composition for the importer: the root layer read, then its sublayers, references and
// payloads composed (TinyUSDZ's composition.hh) from the layers at hand: a .usdz package's own
// files, or the loose layers the caller passes by name. What no layer at hand provides is not
// loaded and said so in one note; the stage is built from what was composed.
#include <algorithm>
#include <cstring>
#include <set>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <composition.hh>
#include <stage.hh>
#include <tinyusdz.hh>
#pragma GCC diagnostic pop

#include "usd_import_parts.h"

namespace rigless {

namespace {

// Layers by name, as TinyUSDZ's resolver asks for them: "./anim.usda", "sub/anim.usda" or a
// name given with a folder the caller did not know match the entry with that path, else the
// one entry with that file name.
struct LayerFiles {
  std::map<std::string, std::pair<const uint8_t*, size_t>> files;

  const std::string* find(std::string name) const {
    while (name.compare(0, 2, "./") == 0) name.erase(0, 2);
    auto exact = files.find(name);
    if (exact != files.end()) return &exact->first;
    const std::string base = name.substr(name.find_last_of('/') + 1);
    const std::string* found = nullptr;
    for (const auto& f : files) {
      const std::string& key = f.first;
      if (key.size() >= base.size() && key.compare(key.size() - base.size(), base.size(), base) == 0 &&
          (key.size() == base.size() || key[key.size() - base.size() - 1] == '/')) {
        if (found) return nullptr;  // two candidates: not ours to choose
        found = &key;
      }
    }
    return found;
  }
};

int resolve_layer(const char* name, const std::vector<std::string>&, std::string* resolved, std::string*, void* user) {
  const std::string* key = static_cast<const LayerFiles*>(user)->find(name);
  if (!key) return -1;
  *resolved = *key;
  return 0;
}

int size_of_layer(const char* resolved, uint64_t* bytes, std::string*, void* user) {
  const auto& files = static_cast<const LayerFiles*>(user)->files;
  auto f = files.find(resolved);
  if (f == files.end()) return -1;
  *bytes = f->second.second;
  return 0;
}

int read_layer(const char* resolved, uint64_t wanted, uint8_t* out, uint64_t* bytes, std::string*, void* user) {
  const auto& files = static_cast<const LayerFiles*>(user)->files;
  auto f = files.find(resolved);
  if (f == files.end()) return -1;
  *bytes = std::min<uint64_t>(wanted, f->second.second);
  if (*bytes) std::memcpy(out, f->second.first, *bytes);
  return 0;
}

// Asset paths of the references and payloads no layer at hand provides, from TinyUSDZ's warnings.
void missing_from_warnings(const std::string& warn, std::set<std::string>& missing) {
  const std::string marker = "Asset not found: `";
  for (size_t at = warn.find(marker); at != std::string::npos; at = warn.find(marker, at + 1)) {
    const size_t begin = at + marker.size(), end = warn.find('`', begin);
    if (end != std::string::npos) missing.insert(warn.substr(begin, end - begin));
  }
}

}  // namespace

Status read_usd_stage(const std::vector<uint8_t>& bytes, const std::string& file_name,
                      const std::map<std::string, std::vector<uint8_t>>& layers, tinyusdz::Stage& stage, Asset& asset) {
  tinyusdz::USDLoadOptions load;
  load.load_assets = false;  // textures and audio are not needed
  load.num_threads = 1;       // the WASM build has no threads
  load.max_memory_limit_in_mb = 1024;
  std::string warn, err;
  tinyusdz::Layer layer;
  if (!tinyusdz::LoadLayerFromMemory(bytes.data(), bytes.size(), file_name, &layer, &warn, &err, load))
    return Status::error("USD: " + first_line(err, "the stage could not be read (corrupt or truncated?)"));
  if (!warn.empty()) asset.notes.push_back("USD reader: " + first_line(warn, ""));
  warn.clear();  // from here on: composition's own, read for the layers it did not find
  // A stage without arcs goes through TinyUSDZ's direct loader, the route of its single-file
  // tools; only a stage with arcs takes the layer -> composition -> stage route.
  if (layer.metas().subLayers.empty() && !layer.check_unresolved_references() && !layer.check_unresolved_payload()) {
    if (!tinyusdz::LoadUSDFromMemory(bytes.data(), bytes.size(), file_name, &stage, &warn, &err, load))
      return Status::error("USD: " + first_line(err, "the stage could not be read (corrupt or truncated?)"));
    return Status::success();
  }

  LayerFiles files;
  tinyusdz::USDZAsset package;
  const bool is_package = tinyusdz::IsUSDZ(bytes.data(), bytes.size());
  if (is_package) {
    std::string package_err;
    if (!tinyusdz::ReadUSDZAssetInfoFromMemory(bytes.data(), bytes.size(), /*asset_on_memory=*/true, &package, &warn,
                                               &package_err))
      return Status::error("USD: " + first_line(package_err, "the package's file list could not be read"));
    for (const auto& entry : package.asset_map)
      files.files[entry.first] = {bytes.data() + entry.second.first, entry.second.second - entry.second.first};
  }
  for (const auto& l : layers) files.files[l.first] = {l.second.data(), l.second.size()};
  tinyusdz::AssetResolutionResolver resolver;
  tinyusdz::AssetResolutionHandler handler;
  handler.resolve_fun = resolve_layer;
  handler.size_fun = size_of_layer;
  handler.read_fun = read_layer;
  handler.userdata = &files;
  resolver.register_wildcard_asset_resolution_handler(handler);

  // Sublayers no layer at hand provides are dropped first: TinyUSDZ refuses the stage for one.
  std::set<std::string> missing;
  int arcs = 0;
  auto& sublayers = layer.metas().subLayers;
  for (auto it = sublayers.begin(); it != sublayers.end();) {
    if (files.find(it->assetPath.GetAssetPath())) {
      ++arcs, ++it;
      continue;
    }
    missing.insert(it->assetPath.GetAssetPath());
    it = sublayers.erase(it);
  }
  auto compose_error = [&](const char* what) {
    return Status::error(std::string("USD: composing ") + what + ": " + first_line(err, "failed"));
  };
  if (!sublayers.empty()) {
    tinyusdz::Layer composed;
    if (!tinyusdz::CompositeSublayers(resolver, layer, &composed, &warn, &err)) return compose_error("sublayers");
    layer = std::move(composed);
  }
  // A referenced layer may reference or sublayer others: compose until nothing is left to do
  // (a bounded number of passes; what cannot be found stays unresolved).
  for (int pass = 0; pass < 8; ++pass) {
    bool changed = false;
    if (layer.check_unresolved_references()) {
      tinyusdz::Layer composed;
      const std::vector<std::string> paths = tinyusdz::ExtractReferencesAssetPaths(layer);
      if (!tinyusdz::CompositeReferences(resolver, layer, &composed, &warn, &err)) return compose_error("references");
      arcs += int(paths.size());
      layer = std::move(composed);
      changed = true;
    }
    if (layer.check_unresolved_payload()) {
      tinyusdz::Layer composed;
      const std::vector<std::string> paths = tinyusdz::ExtractPayloadAssetPaths(layer);
      if (!tinyusdz::CompositePayload(resolver, layer, &composed, &warn, &err)) return compose_error("payloads");
      arcs += int(paths.size());
      layer = std::move(composed);
      changed = true;
    }
    if (!changed) break;
  }
  missing_from_warnings(warn, missing);
  if (!tinyusdz::LayerToStage(std::move(layer), &stage, &warn, &err) || !stage.commit())
    return Status::error("USD: " + first_line(err, "the composed stage could not be built"));

  if (!missing.empty()) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    asset.notes.push_back(
        "composition: not loaded (" + list +
        "): " + (is_package ? "not in the package" : "only this file was given; a .usdz package carries its layers"));
  } else if (arcs) {
    asset.notes.push_back("composition: sublayers, references and payloads composed from " +
                          std::string(is_package ? "the package" : "the layers given"));
  }
  return Status::success();
}

}  // namespace rigless
