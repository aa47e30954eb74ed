// Assets and files: import (glTF/GLB, BVH, OBJ, FBX), the built-in samples, FK read-outs and export.
#include <emscripten/bind.h>

#include <string>
#include <vector>

#include "../src/core/fk.h"
#include "../src/io/bvh.h"
#include "../src/io/gltf.h"
#include "../src/io/load.h"
#include "../src/io/obj.h"
#include "../src/samples/samples.h"
#include "asset_handle.h"
#include "marshal.h"

namespace rigless::bindings {

val AssetHandle::load(const val& bytes, const std::string& file_name, float unit_scale) {
  LoadOptions options;
  options.unit_scale = unit_scale;
  return status_value(load_asset(numbers_from<uint8_t>(bytes), file_name, options, asset_));
}

val AssetHandle::makeSample(const std::string& name) { return status_value(make_sample(name, asset_)); }

val AssetHandle::info() const {
  val out = val::object();
  const Skeleton& sk = asset_.skeleton;
  out.set("format", asset_.source_format);
  out.set("unitScale", asset_.unit_scale);
  out.set("figureHeight", rest_height(sk));
  val parents = val::array();
  for (int j = 0; j < sk.joint_count(); ++j) parents.call<void>("push", sk.parents[j]);
  out.set("jointNames", strings_js(sk.names));
  out.set("parents", parents);
  val clips = val::array();
  for (const Clip& c : asset_.clips) {
    val ci = val::object();
    ci.set("name", c.name);
    ci.set("fps", c.fps);
    ci.set("frames", c.frame_count);
    ci.set("duration", c.duration());
    val weights = val::array();  // [{ mesh, targets, weights: Float32Array #frames*#targets }]
    for (const MorphWeights& w : c.morph_weights) {
      val wi = val::object();
      wi.set("mesh", w.mesh);
      wi.set("targets", w.target_count);
      wi.set("weights", floats_js(w.weights));
      weights.call<void>("push", wi);
    }
    ci.set("morphWeights", weights);
    clips.call<void>("push", ci);
  }
  out.set("clips", clips);
  val meshes = val::array();
  for (const Mesh& m : asset_.meshes) {
    val mi = val::object();
    mi.set("name", m.name);
    mi.set("vertices", m.vertex_count());
    mi.set("triangles", m.triangle_count());
    mi.set("skinned", m.skinned());
    mi.set("morphTargets", static_cast<int>(m.morph_targets.size()));
    meshes.call<void>("push", mi);
  }
  out.set("meshes", meshes);
  out.set("notes", strings_js(asset_.notes));
  return out;
}

val AssetHandle::restLocal() const { return transforms_js(asset_.skeleton.rest_local); }

val AssetHandle::clipLocal(int clip) const {
  if (!has_clip(clip)) return val::null();
  return transforms_js(asset_.clips[clip].local);
}

val AssetHandle::modelMatrices(int clip, float frame) const {
  if (!has_clip(clip)) return val::null();
  std::vector<Transform> local;
  std::vector<Mat4> model;
  asset_.clips[clip].sample(frame, local);
  local_to_model(asset_.skeleton, local, model);
  return typed_array("Float32Array", model.empty() ? nullptr : model[0].data(), model.size() * 16);
}

// #frames x #J x 16 floats: the model-space matrices of every frame of a clip, in one call.
val AssetHandle::clipModelMatrices(int clip) const {
  if (!has_clip(clip)) return val::null();
  const Clip& c = asset_.clips[clip];
  std::vector<float> out;
  out.reserve(static_cast<size_t>(c.frame_count) * c.joint_count * 16);
  std::vector<Transform> local;
  std::vector<Mat4> model;
  for (int f = 0; f < c.frame_count; ++f) {
    c.sample(static_cast<float>(f), local);
    local_to_model(asset_.skeleton, local, model);
    for (const Mat4& m : model) out.insert(out.end(), m.data(), m.data() + 16);
  }
  return floats_js(out);
}

val AssetHandle::modelPositions(int clip) const {
  if (!has_clip(clip)) return val::null();
  const Clip& c = asset_.clips[clip];
  std::vector<Vec3> all, p;
  all.reserve(static_cast<size_t>(c.frame_count) * c.joint_count);
  for (int f = 0; f < c.frame_count; ++f) {
    model_positions(asset_.skeleton, c, static_cast<float>(f), p);
    all.insert(all.end(), p.begin(), p.end());
  }
  return vec3s_js(all);
}

double AssetHandle::fkThroughput(int clip, int repeats) const {
  if (!has_clip(clip)) return 0;
  const Clip& c = asset_.clips[clip];
  std::vector<Transform> local;
  std::vector<Mat4> model;
  double sink = 0;
  for (int r = 0; r < repeats; ++r)
    for (int f = 0; f < c.frame_count; ++f) {
      c.sample(static_cast<float>(f), local);
      local_to_model(asset_.skeleton, local, model);
      sink += model.back()(0, 3);
    }
  return sink == sink ? static_cast<double>(repeats) * c.frame_count * c.joint_count : 0;
}

val AssetHandle::mesh(int index) const {
  if (index < 0 || index >= static_cast<int>(asset_.meshes.size())) return val::null();
  return mesh_js(asset_.meshes[index]);
}

val AssetHandle::exportAs(const std::string& format, int clip) const {
  std::vector<uint8_t> out;
  std::string text;
  Status s;
  if (format == "glb") {
    s = export_glb(asset_, clip, out);
  } else if (format == "bvh") {
    s = export_bvh(asset_, clip < 0 ? 0 : clip, text);
  } else if (format == "obj") {
    s = export_obj(asset_, text);
  } else {
    s = Status::error("unknown export format '" + format + "' (expected glb, bvh or obj)");
  }
  if (!s) return error_value(s.message);
  if (!text.empty()) out.assign(text.begin(), text.end());
  val result = ok_value();
  result.set("bytes", bytes_js(out));
  return result;
}

namespace {

val sampleNames() { return strings_js(sample_names()); }

// Fills `out` with the input's skeleton and meshes and, as its only clip, clip `clip` (name, fps,
// morph weights) holding `local` (Float32Array #frames*#J*10, clipLocal's layout): a clip computed
// by another core (the walk view's adapt worker) shown without reading an exported file back.
val assetWithClipLocal(AssetHandle& out, const AssetHandle& input, int clip, const val& local) {
  const Asset& in = input.asset();
  if (clip < 0 || clip >= static_cast<int>(in.clips.size()))
    return error_value("clip " + std::to_string(clip) + " does not exist (the asset has " +
                       std::to_string(in.clips.size()) + ")");
  Clip c = in.clips[clip];
  const std::vector<float> v = floats_from(local);
  if (v.size() != c.local.size() * 10)
    return error_value("clip '" + c.name + "': " + std::to_string(v.size()) + " local values, expected " +
                       std::to_string(c.local.size() * 10) + " (#frames*#joints*10)");
  for (size_t i = 0; i < c.local.size(); ++i) c.local[i] = transform_from(&v[i * 10]);
  const Status s = c.validate(in.skeleton);
  if (!s) return error_value(s.message);
  Asset a = in;
  a.clips = {std::move(c)};
  out.set_asset(std::move(a));
  return ok_value();
}

}  // namespace
}  // namespace rigless::bindings

EMSCRIPTEN_BINDINGS(rigless_asset) {
  using namespace rigless::bindings;
  emscripten::class_<AssetHandle>("AssetHandle")
      .constructor<>()
      .function("load", &AssetHandle::load)
      .function("makeSample", &AssetHandle::makeSample)
      .function("info", &AssetHandle::info)
      .function("restLocal", &AssetHandle::restLocal)
      .function("clipLocal", &AssetHandle::clipLocal)
      .function("modelMatrices", &AssetHandle::modelMatrices)
      .function("modelPositions", &AssetHandle::modelPositions)
      .function("clipModelMatrices", &AssetHandle::clipModelMatrices)
      .function("fkThroughput", &AssetHandle::fkThroughput)
      .function("mesh", &AssetHandle::mesh)
      .function("exportAs", &AssetHandle::exportAs);
  emscripten::function("sampleNames", &sampleNames);
  emscripten::function("assetWithClipLocal", &assetWithClipLocal);
}
