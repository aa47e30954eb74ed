// AssetHandle: an imported or generated asset living in the WASM heap, the input of the terrain,
// crowd and export calls of the other bindings files. JS must call delete().
#pragma once

#include <emscripten/val.h>

#include <string>
#include <utility>

#include "../src/core/asset.h"

namespace rigless::bindings {

// A new handle is empty; load() or makeSample() fills it and reports { ok, error }.
class AssetHandle {
 public:
  emscripten::val load(const emscripten::val& bytes, const std::string& file_name, float unit_scale);
  emscripten::val makeSample(const std::string& name);
  // { format, unitScale, figureHeight, jointNames, parents, clips: [{ name, fps, frames, duration,
  //   morphWeights }], meshes: [{ name, vertices, triangles, skinned, morphTargets }], notes }
  emscripten::val info() const;
  // #J x 10 floats (local rest transforms, the transform layout of marshal.h).
  emscripten::val restLocal() const;
  // #frames x #J x 10 floats, same layout as restLocal; null for a missing clip.
  emscripten::val clipLocal(int clip) const;
  // #J x 16 floats, column-major model-space matrices at a (fractional) frame.
  emscripten::val modelMatrices(int clip, float frame) const;
  // #frames x #J x 3 floats: model-space joint positions on every frame of a clip.
  emscripten::val modelPositions(int clip) const;
  emscripten::val clipModelMatrices(int clip) const;
  // Runs FK over every frame `repeats` times; returns the number of joint transforms computed
  // (used by the benchmark to time the core without JS copies).
  double fkThroughput(int clip, int repeats) const;
  emscripten::val mesh(int index) const;
  // format: "glb", "bvh" or "obj"; clip -1 = all clips (GLB) / first clip (BVH); OBJ writes every mesh.
  emscripten::val exportAs(const std::string& format, int clip) const;

  const Asset& asset() const { return asset_; }
  void set_asset(Asset a) { asset_ = std::move(a); }  // for jobs that make a new asset (terrain, crowd)

 private:
  bool has_clip(int clip) const { return clip >= 0 && clip < static_cast<int>(asset_.clips.size()); }
  Asset asset_;
};

}  // namespace rigless::bindings
