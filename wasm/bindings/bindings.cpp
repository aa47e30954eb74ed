// The only file that knows about Emscripten: handles in, JS-owned typed arrays and
// { ok, error } values out. No C++ exception or abort may cross this boundary.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <string>
#include <vector>

#include "../src/core/fk.h"
#include "../src/io/bvh.h"
#include "../src/io/gltf.h"
#include "../src/io/load.h"
#include "../src/io/obj.h"
#include "../src/samples/samples.h"

using emscripten::val;
using namespace rigless;

namespace {

// Copies a C++ array into a new JS typed array (never a view of WASM memory).
template <typename T>
val to_js(const char* type, const T* data, size_t count) {
  val out = val::global(type).new_(count);
  if (count) out.call<void>("set", emscripten::typed_memory_view(count, data));
  return out;
}
val floats(const std::vector<float>& v) { return to_js("Float32Array", v.data(), v.size()); }

std::vector<uint8_t> bytes_from_js(const val& array) {
  return emscripten::convertJSArrayToNumberVector<uint8_t>(array);
}

val error_value(const std::string& message) {
  val out = val::object();
  out.set("ok", false);
  out.set("error", message);
  return out;
}

void push_transform(std::vector<float>& out, const Transform& t) {
  out.insert(out.end(), {t.translation.x(), t.translation.y(), t.translation.z(), t.rotation.x(), t.rotation.y(),
                         t.rotation.z(), t.rotation.w(), t.scale.x(), t.scale.y(), t.scale.z()});
}

// An imported or generated asset living in the WASM heap; JS must call delete().
// A new handle is empty; load() or makeSample() fills it and reports { ok, error }.
class AssetHandle {
 public:
  val load(const val& bytes, const std::string& file_name, float unit_scale) {
    LoadOptions options;
    options.unit_scale = unit_scale;
    return result(load_asset(bytes_from_js(bytes), file_name, options, asset_));
  }

  val makeSample(const std::string& name) { return result(make_sample(name, asset_)); }

  val info() const {
    val out = val::object();
    const Skeleton& sk = asset_.skeleton;
    out.set("format", asset_.source_format);
    out.set("unitScale", asset_.unit_scale);
    out.set("figureHeight", rest_height(sk));
    val names = val::array(), parents = val::array();
    for (int j = 0; j < sk.joint_count(); ++j) {
      names.call<void>("push", sk.names[j]);
      parents.call<void>("push", sk.parents[j]);
    }
    out.set("jointNames", names);
    out.set("parents", parents);
    val clips = val::array();
    for (const Clip& c : asset_.clips) {
      val ci = val::object();
      ci.set("name", c.name);
      ci.set("fps", c.fps);
      ci.set("frames", c.frame_count);
      ci.set("duration", c.duration());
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
    val notes = val::array();
    for (const std::string& n : asset_.notes) notes.call<void>("push", n);
    out.set("notes", notes);
    return out;
  }

  // #J x 10 floats: translation xyz, rotation quaternion xyzw, scale xyz (local).
  val restLocal() const {
    std::vector<float> out;
    for (const Transform& t : asset_.skeleton.rest_local) push_transform(out, t);
    return floats(out);
  }

  // #frames x #J x 10 floats, same layout as restLocal.
  val clipLocal(int clip) const {
    if (!has_clip(clip)) return val::null();
    std::vector<float> out;
    for (const Transform& t : asset_.clips[clip].local) push_transform(out, t);
    return floats(out);
  }

  // #J x 16 floats, column-major model-space matrices at a (fractional) frame.
  val modelMatrices(int clip, float frame) const {
    if (!has_clip(clip)) return val::null();
    std::vector<Transform> local;
    std::vector<Mat4> model;
    asset_.clips[clip].sample(frame, local);
    local_to_model(asset_.skeleton, local, model);
    return to_js("Float32Array", model.empty() ? nullptr : model[0].data(), model.size() * 16);
  }

  // #frames x #J x 3 floats: model-space joint positions on every frame of a clip.
  val modelPositions(int clip) const {
    if (!has_clip(clip)) return val::null();
    const Clip& c = asset_.clips[clip];
    std::vector<float> out;
    out.reserve(static_cast<size_t>(c.frame_count) * c.joint_count * 3);
    std::vector<Vec3> p;
    for (int f = 0; f < c.frame_count; ++f) {
      model_positions(asset_.skeleton, c, static_cast<float>(f), p);
      for (const Vec3& v : p) out.insert(out.end(), {v.x(), v.y(), v.z()});
    }
    return floats(out);
  }

  // Runs FK over every frame `repeats` times; returns the number of joint transforms computed
  // (used by the benchmark to time the core without JS copies).
  double fkThroughput(int clip, int repeats) const {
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

  val mesh(int index) const {
    if (index < 0 || index >= static_cast<int>(asset_.meshes.size())) return val::null();
    const Mesh& m = asset_.meshes[index];
    val out = val::object();
    out.set("name", m.name);
    out.set("positions", to_js("Float32Array", m.positions.empty() ? nullptr : m.positions[0].data(),
                               m.positions.size() * 3));
    out.set("indices", to_js("Uint32Array", m.triangles.empty() ? nullptr : m.triangles[0].data(),
                             m.triangles.size() * 3));
    if (!m.normals.empty()) out.set("normals", to_js("Float32Array", m.normals[0].data(), m.normals.size() * 3));
    if (!m.uvs.empty()) out.set("uvs", to_js("Float32Array", m.uvs[0].data(), m.uvs.size() * 2));
    if (m.skinned()) {
      out.set("skinJoints", to_js("Uint16Array", m.skin_joints[0].data(), m.skin_joints.size() * 4));
      out.set("skinWeights", to_js("Float32Array", m.skin_weights[0].data(), m.skin_weights.size() * 4));
    }
    if (!m.inverse_bind.empty())
      out.set("inverseBind", to_js("Float32Array", m.inverse_bind[0].data(), m.inverse_bind.size() * 16));
    val morphs = val::array();
    for (const MorphTarget& t : m.morph_targets) {
      val mt = val::object();
      mt.set("name", t.name);
      mt.set("deltas", to_js("Float32Array", t.position_deltas.empty() ? nullptr : t.position_deltas[0].data(),
                             t.position_deltas.size() * 3));
      morphs.call<void>("push", mt);
    }
    out.set("morphTargets", morphs);
    return out;
  }

  // format: "glb", "bvh" or "obj"; clip -1 = all clips (GLB) / first clip (BVH); OBJ writes mesh 0.
  val exportAs(const std::string& format, int clip) const {
    std::vector<uint8_t> bytes;
    std::string text;
    Status s;
    if (format == "glb") {
      s = export_glb(asset_, clip, bytes);
    } else if (format == "bvh") {
      s = export_bvh(asset_, clip < 0 ? 0 : clip, text);
    } else if (format == "obj") {
      s = asset_.meshes.empty() ? Status::error("nothing to write as OBJ: the asset has no mesh")
                                : export_obj(asset_.meshes[0], text);
    } else {
      s = Status::error("unknown export format '" + format + "' (expected glb, bvh or obj)");
    }
    if (!s) return error_value(s.message);
    if (!text.empty()) bytes.assign(text.begin(), text.end());
    val out = val::object();
    out.set("ok", true);
    out.set("bytes", to_js("Uint8Array", bytes.data(), bytes.size()));
    return out;
  }

  const Asset& asset() const { return asset_; }

 private:
  static val result(const Status& s) {
    if (!s) return error_value(s.message);
    val out = val::object();
    out.set("ok", true);
    return out;
  }
  bool has_clip(int clip) const { return clip >= 0 && clip < static_cast<int>(asset_.clips.size()); }
  Asset asset_;
};

val sampleNames() {
  val out = val::array();
  for (const std::string& n : sample_names()) out.call<void>("push", n);
  return out;
}

}  // namespace

EMSCRIPTEN_BINDINGS(rigless_core) {
  emscripten::class_<AssetHandle>("AssetHandle")
      .constructor<>()
      .function("load", &AssetHandle::load)
      .function("makeSample", &AssetHandle::makeSample)
      .function("info", &AssetHandle::info)
      .function("restLocal", &AssetHandle::restLocal)
      .function("clipLocal", &AssetHandle::clipLocal)
      .function("modelMatrices", &AssetHandle::modelMatrices)
      .function("modelPositions", &AssetHandle::modelPositions)
      .function("fkThroughput", &AssetHandle::fkThroughput)
      .function("mesh", &AssetHandle::mesh)
      .function("exportAs", &AssetHandle::exportAs);
  emscripten::function("sampleNames", &sampleNames);
}
