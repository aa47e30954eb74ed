// The one conversion per type between the core and JS, shared by every bindings file.
// Everything returned to JS is a JS-owned copy (never a view of WASM memory, which a heap growth
// detaches). Readers of JS objects take a fallback for a missing or mistyped field, so untrusted
// objects never throw. Layouts:
//   Vec3 arrays   Float32Array #N*3
//   transforms    #J*10 floats: translation xyz, rotation quaternion xyzw, scale xyz
//   triangles     Uint32Array #F*3
//   Status        { ok: true } or { ok: false, error: message }
#pragma once

#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "../src/core/mesh.h"
#include "../src/core/status.h"
#include "../src/core/transform.h"

namespace rigless::bindings {

using emscripten::val;

// ---- typed arrays ----

/** A new JS typed array of `type` ("Float32Array", "Uint32Array", ...) holding a copy of data. */
template <typename T>
val typed_array(const char* type, const T* data, size_t count) {
  val out = val::global(type).new_(count);
  if (count) out.call<void>("set", emscripten::typed_memory_view(count, data));
  return out;
}
val floats_js(const std::vector<float>& v);
val bytes_js(const std::vector<uint8_t>& v);

/** The numbers of a JS array or typed array; undefined or null gives an empty vector. */
template <typename T>
std::vector<T> numbers_from(const val& array) {
  if (array.isUndefined() || array.isNull()) return {};
  return emscripten::convertJSArrayToNumberVector<T>(array);
}
inline std::vector<float> floats_from(const val& array) { return numbers_from<float>(array); }

// ---- Vec3 ----

/** A plain JS array [x, y, z]. */
val vec3_js(const Vec3& v);
/** Float32Array #N*3. */
val vec3s_js(const std::vector<Vec3>& v);
/** #N*3 numbers to N points (a trailing partial triple is dropped). */
std::vector<Vec3> vec3s_from(const val& array);

// ---- transforms ----

/** 10 floats (the layout above) to a transform. The quaternion is normalised unless it is unit to
 *  float precision already, so poses written by the core read back bit for bit. */
Transform transform_from(const float* f);
/** Appends the 10 floats of t. */
void push_transform(std::vector<float>& out, const Transform& t);
/** Float32Array #J*10. */
val transforms_js(const std::vector<Transform>& local);
/** `count` transforms from f[offset...]; false when f is too short or a value is not finite. */
bool finite_transforms_from(const std::vector<float>& f, size_t offset, int count, std::vector<Transform>& out);

// ---- meshes ----

using Triangles = std::vector<std::array<uint32_t, 3>>;
/** Uint32Array #F*3. */
val triangles_js(const Triangles& t);
/** #F*3 indices to F triangles (a trailing partial triple is dropped). */
Triangles triangles_from(const val& array);
/** { name, positions, indices, normals?, uvs?, skinJoints?, skinWeights?, inverseBind?, morphTargets: [{ name, deltas }] } */
val mesh_js(const Mesh& m);

// ---- Status and other values ----

val ok_value();
val error_value(const std::string& message);
val status_value(const Status& s);
/** A JS array of strings. */
val strings_js(const std::vector<std::string>& v);

// ---- fields of untrusted JS objects ----

/** o[key] when it is a number, else fallback (also when o is undefined or null). */
float number_field(const val& o, const char* key, float fallback);
/** number_field rounded to the nearest integer. */
int integer_field(const val& o, const char* key, int fallback);
/** o[key] when it is a string, else fallback. */
std::string text_field(const val& o, const char* key, const std::string& fallback);
/** o[key] when it is true or false, else fallback. */
bool boolean_field(const val& o, const char* key, bool fallback);

}  // namespace rigless::bindings
