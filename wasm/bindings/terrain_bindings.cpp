// Terrain adaptation and crowd placement: grounds (GroundHandle), the clip analysis, single
// stages for inspection, the whole adapt job, and one crowd agent's clip placed. Clips come from
// AssetHandles; parameters cross as one object keyed by the names of wasm/js/params/terrain.mjs.
#include <emscripten/bind.h>

#include <cmath>

#include <string>
#include <type_traits>
#include <vector>

#include "../src/ground/ground.h"
#include "../src/ground/ground_frame.h"
#include "../src/ground/presets.h"
#include "../src/terrain/adapt.h"
#include "../src/terrain/hip_target.h"
#include "../src/terrain/motion.h"
#include "../src/terrain/place_clip.h"
#include "../src/terrain/placement.h"
#include "../src/terrain/root_projection.h"
#include "../src/terrain/spring.h"
#include "asset_handle.h"
#include "marshal.h"

using namespace rigless;
using namespace rigless::bindings;

namespace {

// Fields of a parameter object from JS: a missing or mistyped one keeps the value it has.
void read_param(const val& o, const char* name, float& v) { v = number_field(o, name, v); }
void read_param(const val& o, const char* name, int& v) { v = integer_field(o, name, v); }
void read_param(const val& o, const char* name, bool& v) { v = boolean_field(o, name, v); }
template <typename Option>
void read_param(const val& o, const char* name, Option& v) {
  option_from_name(text_field(o, name, ""), v);
}
template <typename T>
val param_js(T v) {
  if constexpr (std::is_enum_v<T>) return val(std::string(option_name(v)));
  else return val(v);
}

// { speedThreshold, ... } keyed by the table's names; missing ones take the defaults.
TerrainParams terrain_params(const val& o) {
  TerrainParams p;
#define RIGLESS_READ(kind, name, member, lo, hi, unit) read_param(o, name, p.member);
  RIGLESS_TERRAIN_PARAMS(RIGLESS_READ)
#undef RIGLESS_READ
  return p;
}

val terrain_params_js(const TerrainParams& p) {
  val o = val::object();
#define RIGLESS_WRITE(kind, name, member, lo, hi, unit) o.set(name, param_js(p.member));
  RIGLESS_TERRAIN_PARAMS(RIGLESS_WRITE)
#undef RIGLESS_WRITE
  return o;
}

// The table as the core was compiled with it, for the test that compares it field by field with
// wasm/js/params/terrain.mjs: [{ name, kind, field, default, min, max, unit, options? }].
template <typename T>
void set_range(val& e, T lo, T hi) {
  e.set("min", lo);
  e.set("max", hi);
}
template <typename Option>
void set_options(val& e, const Option& v) {
  val names = val::array();
  for (const char* n : option_names(v)) names.call<void>("push", std::string(n));
  e.set("options", names);
}
val terrainParamTable() {
  const TerrainParams p;
  val out = val::array();
#define RIGLESS_ENTRY_number(e, member, lo, hi) set_range(e, lo, hi);
#define RIGLESS_ENTRY_integer RIGLESS_ENTRY_number
#define RIGLESS_ENTRY_boolean(e, member, lo, hi)
#define RIGLESS_ENTRY_option(e, member, lo, hi) set_options(e, p.member);
#define RIGLESS_ENTRY(kind, name, member, lo, hi, unit)                \
  {                                                                    \
    val e = val::object();                                             \
    e.set("name", std::string(name));                                  \
    e.set("kind", std::string(#kind));                                 \
    e.set("field", std::string(#member));                              \
    e.set("default", param_js(p.member));                              \
    e.set("unit", std::string(unit));                                  \
    RIGLESS_ENTRY_##kind(e, member, lo, hi) out.call<void>("push", e); \
  }
  RIGLESS_TERRAIN_PARAMS(RIGLESS_ENTRY)
#undef RIGLESS_ENTRY
#undef RIGLESS_ENTRY_option
#undef RIGLESS_ENTRY_boolean
#undef RIGLESS_ENTRY_integer
#undef RIGLESS_ENTRY_number
  return out;
}

std::vector<FootSpec> foot_specs(const val& a) {
  std::vector<FootSpec> out;
  if (a.isUndefined() || a.isNull()) return out;
  for (int i = 0; i < a["length"].as<int>(); ++i)
    out.push_back({text_field(a[i], "ankle", ""), text_field(a[i], "heel", ""), text_field(a[i], "ball", ""),
                   text_field(a[i], "toe", "")});
  return out;
}

std::vector<ContactTag> contact_tags(const val& a) {
  std::vector<ContactTag> out;
  if (a.isUndefined() || a.isNull()) return out;
  for (int i = 0; i < a["length"].as<int>(); ++i) {
    ContactTag t;
    t.point = integer_field(a[i], "point", -1);
    t.first = integer_field(a[i], "first", 0);
    t.last = integer_field(a[i], "last", -1);
    t.down = !a[i]["down"].isFalse();
    out.push_back(t);
  }
  return out;
}

GroundPreset ground_preset(const val& o) {
  GroundPreset p;
  p.kind = text_field(o, "kind", p.kind);
  const std::vector<float> origin = floats_from(o["origin"]);
  if (origin.size() == 3) p.origin = Vec3(origin[0], origin[1], origin[2]);
  p.heading = number_field(o, "heading", p.heading);
  p.extent = number_field(o, "extent", p.extent);
  p.riser = number_field(o, "riser", p.riser);
  p.tread = number_field(o, "tread", p.tread);
  p.count = integer_field(o, "count", p.count);
  p.slope_degrees = number_field(o, "slopeDegrees", p.slope_degrees);
  p.slope_length = number_field(o, "slopeLength", p.slope_length);
  p.amplitude = number_field(o, "amplitude", p.amplitude);
  p.wavelength = number_field(o, "wavelength", p.wavelength);
  p.spacing = number_field(o, "spacing", p.spacing);
  return p;
}

// A ground to adapt to, with its bounding-volume tree; JS must call delete().
class GroundHandle {
 public:
  val fromAsset(const AssetHandle& asset, const std::string& what) {
    return status_value(make_ground(asset.asset().meshes, what, ground_));
  }  // options { up: 'y' | 'z' | 'auto' (Z-up when the shape says so), unitScale: metres per unit (1) }
  // → { ok, conversion ('' or what was done), zUpGuess, areaFacingY, areaFacingZ } or { ok: false, error }
  val fromAssetInFrame(const AssetHandle& asset, const std::string& what, const val& options) {
    const float scale = number_field(options, "unitScale", 1.0f);
    if (!(scale > 0.0f) || !std::isfinite(scale))
      return error_value(what + ": the unit scale must be a positive number");
    const Status s = make_ground(asset.asset().meshes, what, ground_);
    if (!s) return status_value(s);
    const GroundFrameGuess g = guess_ground_frame(ground_, 0.0f);
    const std::string up = text_field(options, "up", "y");
    const bool z_up = up == "z" || (up == "auto" && g.z_up);
    convert_ground_frame(ground_, z_up, scale);
    val out = ok_value();
    out.set("conversion", describe_ground_conversion(z_up, scale));
    out.set("zUpGuess", g.z_up);
    out.set("areaFacingY", g.area_facing_y);
    out.set("areaFacingZ", g.area_facing_z);
    return out;
  }

  val fromPreset(const val& preset) {
    Mesh m;
    Status s = make_preset_ground(ground_preset(preset), m);
    if (s) s = make_ground({m}, "ground preset " + m.name, ground_);
    return status_value(s);
  }
  // heights: Float32Array #nx*#nz, row-major along x.
  val fromHeightField(const val& heights, int nx, int nz, float x0, float z0, float dx, float dz) {
    return status_value(make_height_field_ground(floats_from(heights), nx, nz, x0, z0, dx, dz, ground_));
  }
  int triangleCount() const { return static_cast<int>(ground_.triangles.size()); }
  int nodeCount() const { return static_cast<int>(ground_.tree.nodes.size()); }
  // points: Float32Array #N*3 → { hit: Uint8Array #N, points, normals: Float32Array #N*3, nodesVisited: Int32Array #N }
  val project(const val& points_js, const val& options) const {
    const std::vector<float> pts = floats_from(points_js);
    ProjectOptions o;
    o.direction = Vec3(number_field(options, "x", 0), number_field(options, "y", -1), number_field(options, "z", 0));
    o.window_above = number_field(options, "above", o.window_above);
    o.window_below = number_field(options, "below", o.window_below);
    const size_t n = pts.size() / 3;
    std::vector<uint8_t> hit(n);
    std::vector<float> out_p(n * 3), out_n(n * 3);
    std::vector<int> visited(n);
    for (size_t i = 0; i < n; ++i) {
      const GroundHit h = project_to_ground(ground_, Vec3(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]), o);
      hit[i] = h.hit;
      visited[i] = h.nodes_visited;
      for (int a = 0; a < 3; ++a) out_p[3 * i + a] = h.point[a], out_n[3 * i + a] = h.normal[a];
    }
    val out = val::object();
    out.set("hit", typed_array("Uint8Array", hit.data(), n));
    out.set("points", floats_js(out_p));
    out.set("normals", floats_js(out_n));
    out.set("nodesVisited", typed_array("Int32Array", visited.data(), n));
    return out;
  }
  // { positions: Float32Array #V*3, indices: Uint32Array #F*3 } for drawing.
  val mesh() const {
    val out = val::object();
    out.set("positions", vec3s_js(ground_.positions));
    out.set("indices", triangles_js(ground_.triangles));
    return out;
  }
  const Ground& ground() const { return ground_; }

 private:
  Ground ground_;
};

const char* role_name(FootRole r) { return r == FootRole::heel ? "heel" : r == FootRole::ball ? "ball" : "toe"; }

val analysis_js(const Skeleton& sk, const TerrainAnalysis& an) {
  val out = ok_value();
  out.set("firstFrame", an.first_frame);
  val floor = val::object();
  floor.set("slopeX", an.floor.slope_x);
  floor.set("slopeZ", an.floor.slope_z);
  floor.set("offset", an.floor.offset);
  floor.set("pivotX", an.floor.pivot_x);
  floor.set("pivotZ", an.floor.pivot_z);
  floor.set("level", std::string(option_name(an.floor.level)));
  floor.set("lowestContact", an.floor.lowest_contact);
  out.set("floor", floor);
  out.set("hip", sk.names[an.feet.hip]);
  val legs = val::array();
  for (const Leg& l : an.feet.legs) {
    val o = val::object();
    o.set("upper", sk.names[l.upper]);
    o.set("knee", sk.names[l.knee]);
    o.set("ankle", sk.names[l.ankle]);
    o.set("length", l.length);
    legs.call<void>("push", o);
  }
  out.set("legs", legs);
  val points = val::array();
  for (int k = 0; k < an.point_count(); ++k) {
    const FootPoint& p = an.point(k);
    val o = val::object();
    o.set("name", p.name);
    o.set("role", std::string(role_name(p.role)));
    o.set("leg", an.point_leg[k]);
    o.set("joint", sk.names[p.joint]);
    o.set("derived", p.derived);
    o.set("offset", vec3_js(p.offset_local));
    o.set("clearance", an.clearance[k]);
    val ranges = val::array();
    for (const ContactRange& r : contact_ranges(an.down[k])) {
      val pair = val::array();
      pair.call<void>("push", r.first);
      pair.call<void>("push", r.last);
      ranges.call<void>("push", pair);
    }
    o.set("ranges", ranges);
    points.call<void>("push", o);
  }
  out.set("points", points);
  out.set("notes", strings_js(an.feet.notes));
  return out;
}

const Clip* clip_of(const AssetHandle& asset, int clip) {
  const Asset& a = asset.asset();
  return clip >= 0 && clip < static_cast<int>(a.clips.size()) ? &a.clips[clip] : nullptr;
}

val terrainDefaults() { return terrain_params_js(TerrainParams{}); }

val terrainSpring(const val& values, float halflife, float fps) {
  std::vector<float> out;
  spring_filter(floats_from(values), halflife, 1.0f / fps, out);
  return floats_js(out);
}

val terrainAnalyse(const AssetHandle& asset, int clip, const val& params, const val& feet, const val& tags) {
  const Clip* c = clip_of(asset, clip);
  if (!c) return error_value("terrain: the asset has no clip " + std::to_string(clip));
  TerrainAnalysis an;
  Clip walked;
  Vec3 velocity;
  const Status s = analyse_walk(asset.asset().skeleton, *c, terrain_params(params), foot_specs(feet),
                                contact_tags(tags), walked, velocity, an);
  if (!s) return error_value(s.message);
  return analysis_js(asset.asset().skeleton, an);
}

// Stage 3 alone: #frames vertical root offsets over a ground.
val terrainRootOffsets(const AssetHandle& asset, int clip, const GroundHandle& ground, const val& params) {
  const Clip* c = clip_of(asset, clip);
  if (!c) return error_value("terrain: the asset has no clip " + std::to_string(clip));
  const TerrainParams p = terrain_params(params);
  TerrainAnalysis an;
  Status s = analyse_clip(asset.asset().skeleton, *c, p, {}, {}, an);
  if (!s) return error_value(s.message);
  ClipMotion m;
  evaluate_motion(asset.asset().skeleton, *c, m);
  std::vector<Vec3> hip(m.frames);
  for (int f = 0; f < m.frames; ++f) hip[f] = m.position(f, an.feet.hip);
  ProjectOptions o;
  o.direction = p.ray_direction;
  o.window_above = p.ray_window_above;
  o.window_below = p.ray_window_below;
  std::vector<float> offsets;
  const std::vector<int> missed = root_offsets(hip, an.floor, ground.ground(), o, p.root_halflife, c->fps, offsets);
  val out = ok_value();
  out.set("offsets", floats_js(offsets));
  out.set("hip", vec3s_js(hip));
  out.set("framesWithoutGround", static_cast<int>(missed.size()));
  return out;
}

// Stage 6 alone. sockets, targets: Float32Array #L*#frames*3; radius: #L; bent: #L*#frames the
// input's socket-ankle distances (empty: the straight legs'); max_accel m/frame^2 (<= 0: none).
val terrainHipOffsets(const val& sockets_js, const val& targets_js, const val& radius_js, const val& bent_js,
                      float halflife, float fps, float max_accel) {
  const std::vector<float> s = floats_from(sockets_js), t = floats_from(targets_js), radius = floats_from(radius_js),
                           bent = floats_from(bent_js);
  const size_t L = radius.size();
  if (!L || s.size() != t.size() || s.size() % (3 * L))
    return error_value("hip offsets: expected #L*#frames*3 sockets and targets");
  const size_t n = s.size() / (3 * L);
  if (!bent.empty() && bent.size() != L * n) return error_value("hip offsets: expected #L*#frames bent leg lengths");
  if (!(halflife >= 0.0f && halflife <= 2.0f) || !(fps > 0.0f && fps <= 1000.0f))
    return error_value("hip offsets: halflife must be in [0, 2] s and fps in (0, 1000]");
  HipReach in;
  in.sockets.assign(L, std::vector<Vec3>(n));
  in.targets.assign(L, std::vector<Vec3>(n));
  in.bent.assign(L, std::vector<float>(n));
  in.radius = radius;
  in.max_radius = radius;
  in.halflife = halflife;
  in.fps = fps;
  in.max_accel = max_accel > 0.0f ? max_accel : 1e30f;
  for (size_t l = 0; l < L; ++l)
    for (size_t f = 0; f < n; ++f) {
      const size_t i = 3 * (l * n + f);
      in.sockets[l][f] = Vec3(s[i], s[i + 1], s[i + 2]);
      in.targets[l][f] = Vec3(t[i], t[i + 1], t[i + 2]);
      in.bent[l][f] = bent.empty() ? radius[l] : bent[l * n + f];
    }
  std::vector<Vec3> out;
  hip_offsets(in, out);
  val r = ok_value();
  r.set("offsets", vec3s_js(out));
  return r;
}

// Lays a preset along the walk the adaptation makes of the clip with `params`: returns the preset
// with origin and heading set.
val terrainPlacePreset(const AssetHandle& asset, int clip, const val& preset, float ahead, const val& params) {
  const Clip* c = clip_of(asset, clip);
  if (!c) return error_value("terrain: the asset has no clip " + std::to_string(clip));
  TerrainAnalysis an;
  Clip walked;
  Vec3 velocity;
  const Status s = analyse_walk(asset.asset().skeleton, *c, terrain_params(params), {}, {}, walked, velocity, an);
  if (!s) return error_value(s.message);
  ClipMotion m;
  evaluate_motion(asset.asset().skeleton, walked, m);
  std::vector<Vec3> hip(m.frames);
  for (int f = 0; f < m.frames; ++f) hip[f] = m.position(f, an.feet.hip);
  GroundPreset p = ground_preset(preset);
  place_preset_along_walk(hip, an.first_frame, an.floor, ahead, p);
  val out = ok_value();
  out.set("origin", vec3_js(p.origin));
  out.set("heading", p.heading);
  return out;
}

// The whole pipeline: fills `out` with the input's skeleton and meshes and the adapted clip.
val terrainAdapt(AssetHandle& out, const AssetHandle& input, int clip, const GroundHandle& ground, const val& params,
                 const val& feet, const val& tags) {
  TerrainAdaptJob job;
  job.input = &input.asset();
  job.clip_index = clip;
  job.ground = &ground.ground();
  job.params = terrain_params(params);
  job.feet = foot_specs(feet);
  job.tags = contact_tags(tags);
  TerrainAdaptResult r;
  const Status s = job.run(r);
  if (!s) return error_value(s.message);
  Asset adapted = input.asset();
  adapted.clips = {r.clip};
  adapted.notes.push_back("terrain adaptation of clip '" + r.clip.name + "'");
  out.set_asset(std::move(adapted));
  val o = analysis_js(input.asset().skeleton, r.analysis);
  o.set("params", terrain_params_js(job.params));
  o.set("rootOffset", floats_js(r.root_offset));
  o.set("forwardVelocity", vec3_js(r.forward_velocity));
  o.set("hipOffset", vec3s_js(r.hip_offset));
  val targets = val::array(), pivots = val::array();
  for (size_t l = 0; l < r.ankle_target.size(); ++l) {
    targets.call<void>("push", vec3s_js(r.ankle_target[l]));
    pivots.call<void>("push", typed_array("Int32Array", r.pivot[l].data(), r.pivot[l].size()));
  }
  o.set("ankleTargets", targets);
  o.set("pivots", pivots);
  const TerrainMetrics& m = r.metrics;
  val q = val::object();
  q.set("maxSink", m.max_sink);
  q.set("maxContactError", m.max_contact_error);
  q.set("maxDrift", m.max_drift);
  q.set("rootAccelInput", m.root_accel_input);
  q.set("rootAccelOutput", m.root_accel_output);
  q.set("boneScaleMin", m.bone_scale_min);
  q.set("boneScaleMax", m.bone_scale_max);
  q.set("minKneeAgreement", m.min_knee_agreement);
  q.set("crouchMedian", m.crouch_median);
  q.set("crouchP95", m.crouch_p95);
  q.set("kneeFlexionInputMedian", m.knee_flexion_input_median);
  q.set("kneeFlexionOutputMedian", m.knee_flexion_output_median);
  q.set("kneeFlexionInputMax", m.knee_flexion_input_max);
  q.set("kneeFlexionOutputMax", m.knee_flexion_output_max);
  q.set("ikUnconvergedFrames", r.ik_unconverged_frames);
  o.set("metrics", q);
  val t = val::object();
  t.set("analysisMs", r.ms_analysis);
  t.set("targetsMs", r.ms_targets);
  t.set("ikMs", r.ms_ik);
  o.set("timings", t);
  return o;
}

// Fills `out` with the input's skeleton and meshes and clip `clip` placed by
// { x, z, heading (degrees), offset (frames), frames (-1 = input + offset) }
// → { ok, startInput: [x, y, z], headingInput (degrees), firstFrame, inPlace }.
val terrainPlaceClip(AssetHandle& out, const AssetHandle& input, int clip, const val& placement) {
  PlaceClipJob job;
  job.input = &input.asset();
  job.clip_index = clip;
  job.x = number_field(placement, "x", 0.0f);
  job.z = number_field(placement, "z", 0.0f);
  job.heading_degrees = number_field(placement, "heading", 0.0f);
  job.offset = integer_field(placement, "offset", 0);
  job.frames = integer_field(placement, "frames", -1);
  Clip placed;
  PlaceClipReport r;
  const Status s = job.run(placed, r);
  if (!s) return error_value(s.message);
  Asset a = input.asset();
  a.clips = {std::move(placed)};
  out.set_asset(std::move(a));
  val o = ok_value();
  o.set("startInput", vec3_js(r.start_input));
  o.set("headingInput", r.heading_input);
  o.set("firstFrame", r.first_frame);
  o.set("inPlace", r.in_place);
  return o;
}

}  // namespace

EMSCRIPTEN_BINDINGS(rigless_terrain) {
  emscripten::class_<GroundHandle>("GroundHandle")
      .constructor<>()
      .function("fromAsset", &GroundHandle::fromAsset)
      .function("fromAssetInFrame", &GroundHandle::fromAssetInFrame)
      .function("fromPreset", &GroundHandle::fromPreset)
      .function("fromHeightField", &GroundHandle::fromHeightField)
      .function("triangleCount", &GroundHandle::triangleCount)
      .function("nodeCount", &GroundHandle::nodeCount)
      .function("project", &GroundHandle::project)
      .function("mesh", &GroundHandle::mesh);
  emscripten::function("terrainDefaults", &terrainDefaults);
  emscripten::function("terrainParamTable", &terrainParamTable);
  emscripten::function("terrainSpring", &terrainSpring);
  emscripten::function("terrainAnalyse", &terrainAnalyse);
  emscripten::function("terrainRootOffsets", &terrainRootOffsets);
  emscripten::function("terrainHipOffsets", &terrainHipOffsets);
  emscripten::function("terrainPlacePreset", &terrainPlacePreset);
  emscripten::function("terrainAdapt", &terrainAdapt);
  emscripten::function("terrainPlaceClip", &terrainPlaceClip);
}
