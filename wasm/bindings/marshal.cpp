#include "marshal.h"

#include <cmath>

namespace rigless::bindings {

val floats_js(const std::vector<float>& v) { return typed_array("Float32Array", v.data(), v.size()); }
val bytes_js(const std::vector<uint8_t>& v) { return typed_array("Uint8Array", v.data(), v.size()); }

val vec3_js(const Vec3& v) {
  val out = val::array();
  for (int a = 0; a < 3; ++a) out.call<void>("push", v[a]);
  return out;
}

val vec3s_js(const std::vector<Vec3>& v) {
  return typed_array("Float32Array", v.empty() ? nullptr : v[0].data(), v.size() * 3);
}

std::vector<Vec3> vec3s_from(const val& array) {
  const std::vector<float> f = floats_from(array);
  std::vector<Vec3> out(f.size() / 3);
  for (size_t i = 0; i < out.size(); ++i) out[i] = Vec3(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
  return out;
}

Transform transform_from(const float* f) {
  Transform t;
  t.translation = Vec3(f[0], f[1], f[2]);
  t.rotation = Quat(f[6], f[3], f[4], f[5]);  // w, x, y, z
  // Within a few float roundings of 1: already unit. A zero or non-finite quaternion stays as it
  // is, for validation to name.
  if (!(std::abs(t.rotation.squaredNorm() - 1.0f) <= 1e-6f)) t.rotation.normalize();
  t.scale = Vec3(f[7], f[8], f[9]);
  return t;
}

void push_transform(std::vector<float>& out, const Transform& t) {
  out.insert(out.end(), {t.translation.x(), t.translation.y(), t.translation.z(), t.rotation.x(), t.rotation.y(),
                         t.rotation.z(), t.rotation.w(), t.scale.x(), t.scale.y(), t.scale.z()});
}

val transforms_js(const std::vector<Transform>& local) {
  std::vector<float> out;
  out.reserve(local.size() * 10);
  for (const Transform& t : local) push_transform(out, t);
  return floats_js(out);
}

bool finite_transforms_from(const std::vector<float>& f, size_t offset, int count, std::vector<Transform>& out) {
  if (count < 0 || f.size() < offset + static_cast<size_t>(count) * 10) return false;
  out.resize(count);
  for (int j = 0; j < count; ++j) {
    const float* p = f.data() + offset + 10 * j;
    for (int k = 0; k < 10; ++k)
      if (!std::isfinite(p[k])) return false;
    out[j] = transform_from(p);
  }
  return true;
}

val triangles_js(const Triangles& t) {
  return typed_array("Uint32Array", t.empty() ? nullptr : t[0].data(), t.size() * 3);
}

Triangles triangles_from(const val& array) {
  const std::vector<uint32_t> idx = numbers_from<uint32_t>(array);
  Triangles out(idx.size() / 3);
  for (size_t f = 0; f < out.size(); ++f) out[f] = {idx[3 * f], idx[3 * f + 1], idx[3 * f + 2]};
  return out;
}

val mesh_js(const Mesh& m) {
  val out = val::object();
  out.set("name", m.name);
  out.set("positions", vec3s_js(m.positions));
  out.set("indices", triangles_js(m.triangles));
  if (!m.normals.empty()) out.set("normals", vec3s_js(m.normals));
  if (!m.uvs.empty()) out.set("uvs", typed_array("Float32Array", m.uvs[0].data(), m.uvs.size() * 2));
  if (m.skinned()) {
    out.set("skinJoints", typed_array("Uint16Array", m.skin_joints[0].data(), m.skin_joints.size() * 4));
    out.set("skinWeights", typed_array("Float32Array", m.skin_weights[0].data(), m.skin_weights.size() * 4));
  }
  if (!m.inverse_bind.empty())
    out.set("inverseBind", typed_array("Float32Array", m.inverse_bind[0].data(), m.inverse_bind.size() * 16));
  val morphs = val::array();
  for (const MorphTarget& t : m.morph_targets) {
    val mt = val::object();
    mt.set("name", t.name);
    mt.set("deltas", vec3s_js(t.position_deltas));
    morphs.call<void>("push", mt);
  }
  out.set("morphTargets", morphs);
  return out;
}

val ok_value() {
  val out = val::object();
  out.set("ok", true);
  return out;
}

val error_value(const std::string& message) {
  val out = val::object();
  out.set("ok", false);
  out.set("error", message);
  return out;
}

val status_value(const Status& s) { return s ? ok_value() : error_value(s.message); }

val strings_js(const std::vector<std::string>& v) {
  val out = val::array();
  for (const std::string& s : v) out.call<void>("push", s);
  return out;
}

float number_field(const val& o, const char* key, float fallback) {
  if (o.isUndefined() || o.isNull()) return fallback;
  const val v = o[key];
  return v.isNumber() ? v.as<float>() : fallback;
}

int integer_field(const val& o, const char* key, int fallback) {
  return static_cast<int>(std::lround(number_field(o, key, static_cast<float>(fallback))));
}

std::string text_field(const val& o, const char* key, const std::string& fallback) {
  if (o.isUndefined() || o.isNull()) return fallback;
  const val v = o[key];
  return v.isString() ? v.as<std::string>() : fallback;
}

bool boolean_field(const val& o, const char* key, bool fallback) {
  if (o.isUndefined() || o.isNull()) return fallback;
  const val v = o[key];
  return v.isTrue() ? true : v.isFalse() ? false : fallback;
}

}  // namespace rigless::bindings
