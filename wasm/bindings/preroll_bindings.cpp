// Pre-roll by Poisson shape interpolation. A PrerollHandle holds one prepared PrerollJob
// (factorised once); frames, measures, sequences and proposals are read from it. Positions cross
// as Float32Array #V*3, triangles as Uint32Array #F*3; everything returned is a JS-owned copy.
#include <emscripten/bind.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "../src/io/gltf.h"
#include "../src/io/obj.h"
#include "../src/preroll/check_shapes.h"
#include "../src/preroll/mannequin_case.h"
#include "../src/preroll/preroll_asset.h"
#include "../src/preroll/preroll_sequence.h"
#include "../src/preroll/tube.h"
#include "marshal.h"

using namespace rigless;
using namespace rigless::bindings;

namespace {

using rigless::preroll::Faces;
using rigless::preroll::Vertices;
namespace pr = rigless::preroll;

Vertices preroll_vertices(const val& array) {
  const std::vector<float> v = floats_from(array);
  Vertices out(static_cast<Eigen::Index>(v.size() / 3), 3);
  for (Eigen::Index i = 0; i < out.rows(); ++i) out.row(i) << v[3 * i], v[3 * i + 1], v[3 * i + 2];
  return out;
}
Faces preroll_faces(const val& array) {
  const std::vector<uint32_t> v = numbers_from<uint32_t>(array);
  Faces out(static_cast<Eigen::Index>(v.size() / 3), 3);
  for (size_t i = 0; i < v.size() / 3 * 3; ++i) out.data()[i] = static_cast<int>(std::min<uint32_t>(v[i], 0x7fffffff));
  return out;
}
val preroll_positions(const Vertices& V) {
  std::vector<float> out(static_cast<size_t>(V.size()));
  for (Eigen::Index i = 0; i < V.size(); ++i) out[i] = static_cast<float>(V.data()[i]);
  return floats_js(out);
}
val preroll_triangles(const Faces& F) {
  const std::vector<uint32_t> tri(F.data(), F.data() + F.size());
  return typed_array("Uint32Array", tri.data(), tri.size());
}
val centre_js(const Eigen::Vector3d& c) { return vec3s_js({Vec3(c.cast<float>())}); }
bool preroll_method(const std::string& name, pr::PrerollMethod& out) {
  if (name == "poisson") out = pr::PrerollMethod::poisson;
  else if (name == "linear") out = pr::PrerollMethod::linear;
  else return false;
  return true;
}
// Positions, or an error naming the shape when the array length is not #V*3 of the neutral.
bool preroll_shape(const val& array, const std::string& what, Vertices& out, std::string& error) {
  if (array.isUndefined() || array.isNull()) {
    error = what + ": no positions";
    return false;
  }
  const int length = array["length"].as<int>();
  if (length % 3 != 0) {
    error = what + ": " + std::to_string(length) + " position numbers is not a multiple of 3";
    return false;
  }
  out = preroll_vertices(array);
  return true;
}
val measures_value(const pr::FrameMeasures& m) {
  val out = val::object();
  out.set("segment", m.segment);
  out.set("t", m.t);
  out.set("areaP95", m.area_p95);
  out.set("areaMax", m.area_max);
  out.set("area", m.area_total);
  out.set("volume", m.volume);
  out.set("volumeDeviation", m.volume_deviation);
  return out;
}

// { ok, segment, frame, areaP95Before, areaP95After, positions? }
val proposal_value(const pr::Proposal& p, bool positions) {
  val out = ok_value();
  out.set("segment", p.segment);
  out.set("frame", p.frame);
  out.set("areaP95Before", p.area_p95_before);
  out.set("areaP95After", p.area_p95_after);
  if (positions) out.set("positions", preroll_positions(p.V));
  return out;
}

class PrerollHandle {
 public:
  // options: { neutral, triangles, target, targetTriangles?, via: [{ name, positions, triangles?, frame }],
  //            frames, hold, settle, ease: 'linear'|'smooth', align: 'auto'|'similarity'|'none'|'matrix',
  //            matrix (16 column-major, model space), path: 'consistent'|'shortest', volume: 'keep'|'free',
  //            nearPiDegrees, intermediates: 'auto'|'none', shotNext?, shotNextTriangles?, shotStep = 1, matchFrames = 8 }
  val setup(const val& o) {
    job_ = std::make_unique<pr::PrerollJob>();
    ready_ = false;
    std::string error;
    if (!preroll_shape(o["neutral"], "neutral", job_->neutral, error) ||
        !preroll_shape(o["target"], "target", job_->target, error))
      return error_value(error);
    if (o["triangles"].isUndefined()) return error_value("neutral: no triangles");
    job_->F = preroll_faces(o["triangles"]);
    if (!o["targetTriangles"].isUndefined() && !o["targetTriangles"].isNull())
      if (Status s = pr::check_same_topology(job_->neutral, job_->F, job_->target, preroll_faces(o["targetTriangles"]),
                                             "target");
          !s)
        return error_value(s.message);
    if (!o["via"].isUndefined()) {
      const int n = o["via"]["length"].as<int>();
      for (int i = 0; i < n; ++i) {
        const val v = o["via"][i];
        pr::PrerollShape shape;
        shape.name = v["name"].isUndefined() ? "via " + std::to_string(i) : v["name"].as<std::string>();
        const std::string who = "intermediate shape '" + shape.name + "'";
        if (!preroll_shape(v["positions"], who, shape.V, error)) return error_value(error);
        if (!v["triangles"].isUndefined() && !v["triangles"].isNull())
          if (Status s = pr::check_same_topology(job_->neutral, job_->F, shape.V, preroll_faces(v["triangles"]), who);
              !s)
            return error_value(s.message);
        const double frame = v["frame"].isNumber() ? v["frame"].as<double>() : -1.0;
        if (frame != static_cast<int>(frame)) return error_value(who + ": its frame must be a whole number");
        shape.frame = static_cast<int>(frame);
        job_->via.push_back(std::move(shape));
      }
    }
    const auto integer = [&](const char* key, int fallback, int& out) {
      const val v = o[key];
      if (v.isUndefined()) return (out = fallback), true;
      const double d = v.isNumber() ? v.as<double>() : 0.5;
      if (d != static_cast<int>(d)) return (error = std::string(key) + " must be a whole number"), false;
      return (out = static_cast<int>(d)), true;
    };
    if (!integer("frames", 0, job_->timing.frames) || !integer("hold", 0, job_->timing.hold) ||
        !integer("settle", 0, job_->timing.settle))
      return error_value(error);
    const std::string ease = o["ease"].isUndefined() ? "linear" : o["ease"].as<std::string>();
    if (ease != "linear" && ease != "smooth") return error_value("ease must be linear or smooth, got '" + ease + "'");
    job_->timing.ease = ease == "smooth" ? pr::Ease::smooth : pr::Ease::linear;
    const std::string align = o["align"].isUndefined() ? "auto" : o["align"].as<std::string>();
    if (align == "auto") job_->align = pr::AlignMode::rigid;
    else if (align == "similarity") job_->align = pr::AlignMode::similarity;
    else if (align == "none") job_->align = pr::AlignMode::none;
    else if (align == "matrix") {
      const std::vector<float> m = emscripten::convertJSArrayToNumberVector<float>(o["matrix"]);
      if (m.size() != 16) return error_value("the alignment matrix needs 16 numbers (column-major 4x4)");
      job_->align = pr::AlignMode::matrix;
      job_->user_alignment.matrix() = Eigen::Map<const Eigen::Matrix4f>(m.data()).cast<double>();
      if (job_->user_alignment.matrix().row(3) != Eigen::RowVector4d(0, 0, 0, 1))
        return error_value("the alignment matrix must be affine (last row 0 0 0 1)");
    } else return error_value("align must be auto, similarity, none or matrix, got '" + align + "'");
    const std::string path = o["path"].isUndefined() ? "consistent" : o["path"].as<std::string>();
    if (path != "consistent" && path != "shortest") return error_value("path must be consistent or shortest");
    job_->path = path == "shortest" ? pr::RotationPath::shortest : pr::RotationPath::consistent;
    const std::string volume = o["volume"].isUndefined() ? "keep" : o["volume"].as<std::string>();
    if (volume != "keep" && volume != "free") return error_value("volume must be keep or free, got '" + volume + "'");
    job_->keep_volume = volume == "keep";
    if (!o["nearPiDegrees"].isUndefined()) job_->near_pi_degrees = o["nearPiDegrees"].as<double>();
    const std::string intermediates = o["intermediates"].isUndefined() ? "auto" : o["intermediates"].as<std::string>();
    if (intermediates != "auto" && intermediates != "none")
      return error_value("intermediates must be auto or none, got '" + intermediates + "'");
    job_->auto_intermediates = intermediates == "auto";
    if (!o["shotNext"].isUndefined() && !o["shotNext"].isNull()) {  // the shot's frame after the target
      if (!preroll_shape(o["shotNext"], "the shot's next frame", job_->shot_next, error)) return error_value(error);
      if (!o["shotNextTriangles"].isUndefined() && !o["shotNextTriangles"].isNull())
        if (Status s = pr::check_same_topology(job_->neutral, job_->F, job_->shot_next,
                                               preroll_faces(o["shotNextTriangles"]), "the shot's next frame");
            !s)
          return error_value(s.message);
      if (!o["shotStep"].isUndefined()) job_->shot_step = o["shotStep"].isNumber() ? o["shotStep"].as<double>() : -1.0;
      if (!integer("matchFrames", job_->match_frames, job_->match_frames)) return error_value(error);
    }
    if (Status s = job_->prepare(); !s) return error_value(s.message);
    ready_ = true;
    return ok_value();
  }

  // { alignment (16, column-major), factorSeconds, keyFrames, closed, vertices, triangles, nearPi: [...] }
  val info() const {
    if (!ready_) return error_value("the pre-roll is not set up");
    val out = ok_value();
    const Eigen::Matrix4f m = job_->alignment.matrix().cast<float>();
    out.set("alignment", typed_array("Float32Array", m.data(), 16));
    out.set("factorSeconds", job_->poisson.factor_seconds);
    val frames = val::array();
    for (int f : job_->key_frames) frames.call<void>("push", f);
    out.set("keyFrames", frames);
    out.set("closed", job_->closed);
    out.set("matchFrames", job_->match_window);
    out.set("vertices", static_cast<int>(job_->neutral.rows()));
    out.set("triangles", static_cast<int>(job_->F.rows()));
    val near = val::array();
    for (const pr::NearPiReport& r : job_->near_pi) {
      val n = val::object();
      n.set("segment", r.segment);
      n.set("fromFrame", r.from_frame);
      n.set("toFrame", r.to_frame);
      n.set("nearPiFaces", r.near_pi_faces);
      n.set("longWayFaces", r.long_way_faces);
      n.set("maxAngleDegrees", r.max_angle_degrees);
      n.set("centre", centre_js(r.centre));
      n.set("faces", typed_array("Uint32Array", r.faces.data(), r.faces.size()));
      near.call<void>("push", n);
    }
    out.set("nearPi", near);
    val proposals = val::array();
    for (const pr::Proposal& p : job_->proposals) proposals.call<void>("push", proposal_value(p, false));
    out.set("proposals", proposals);
    val given = val::array();
    for (int f : job_->given_key_frames()) given.call<void>("push", f);
    out.set("givenKeyFrames", given);
    return out;
  }

  // { ok, positions: Float32Array #V*3, measures, faceDeviation: Float32Array #F }
  val frame(int f, const std::string& method) const {
    pr::PrerollMethod m;
    if (Status s = check(f, method, m); !s) return error_value(s.message);
    Vertices X;
    job_->frame(f, m, X);
    Eigen::VectorXd dev;
    val out = ok_value();
    out.set("measures", measures_value(job_->measure(f, X, &dev)));
    out.set("positions", preroll_positions(X));
    const Eigen::VectorXf devf = dev.cast<float>();
    out.set("faceDeviation", typed_array("Float32Array", devf.data(), static_cast<size_t>(devf.size())));
    return out;
  }

  // { ok, positions: Float32Array (N+1)*#V*3, measures: [...], areaP95, volumeDeviationMax, stepRatio, secondsPerFrame,
  //   selfIntersections: [{ frame, pairs, faces: Uint32Array, centre: Float32Array 3 }] (when crossings) }
  val sequence(const std::string& method, bool crossings) const {
    pr::PrerollMethod m;
    if (Status s = check(0, method, m); !s) return error_value(s.message);
    pr::PrerollSequence seq;
    pr::evaluate_sequence(*job_, m, seq, crossings);
    std::vector<float> all;
    all.reserve(seq.frames.size() * static_cast<size_t>(job_->neutral.size()));
    for (const Vertices& X : seq.frames)
      for (Eigen::Index i = 0; i < X.size(); ++i) all.push_back(static_cast<float>(X.data()[i]));
    val out = ok_value();
    out.set("positions", floats_js(all));
    val measures = val::array();
    for (const pr::FrameMeasures& fm : seq.measures) measures.call<void>("push", measures_value(fm));
    out.set("measures", measures);
    out.set("areaP95", seq.area_p95);
    out.set("volumeDeviationMax", seq.volume_deviation_max);
    out.set("stepRatio", seq.step_ratio);
    out.set("secondsPerFrame", seq.seconds_per_frame);
    val crossing = val::array();
    for (const pr::SelfIntersectionReport& r : seq.self_intersections) {
      val c = val::object();
      c.set("frame", r.frame);
      c.set("pairs", r.pairs);
      c.set("faces", typed_array("Uint32Array", r.faces.data(), r.faces.size()));
      c.set("centre", centre_js(r.centre));
      crossing.call<void>("push", c);
    }
    out.set("selfIntersections", crossing);
    return out;
  }

  // { ok, frame, positions } a proposed intermediate shape for a key segment.
  val propose(int segment) const {
    if (!ready_) return error_value("the pre-roll is not set up");
    pr::Proposal p;
    if (Status s = job_->propose_intermediate(segment, p); !s) return error_value(s.message);
    return proposal_value(p, true);
  }

  // One frame as an OBJ (through the core's exporter): { ok, bytes }.
  val exportObj(int f, const std::string& method, const std::string& name) const {
    pr::PrerollMethod m;
    if (Status s = check(f, method, m); !s) return error_value(s.message);
    Vertices X;
    job_->frame(f, m, X);
    return obj_bytes(X, name);
  }

  // Any shape of this topology (e.g. a proposed intermediate) as an OBJ: { ok, bytes }.
  val shapeObj(const val& positions, const std::string& name) const {
    if (!ready_) return error_value("the pre-roll is not set up");
    Vertices X;
    std::string error;
    if (!preroll_shape(positions, name, X, error)) return error_value(error);
    if (Status s = pr::check_same_topology(job_->neutral, job_->F, X, Faces(), name); !s) return error_value(s.message);
    return obj_bytes(X, name);
  }

  // The sequence as one GLB: frame 0 as the mesh, frames 1..N as morph targets "frame_0001"...,
  // played by a one-hot morph-weight animation at `fps`. { ok, bytes }.
  val exportGlb(const std::string& method, const std::string& name, double fps) const {
    pr::PrerollMethod m;
    if (Status s = check(0, method, m); !s) return error_value(s.message);
    Asset asset;
    if (Status s = pr::preroll_sequence_asset(*job_, m, name, static_cast<float>(fps), asset); !s)
      return error_value(s.message);
    std::vector<uint8_t> bytes;
    if (Status s = export_glb(asset, -1, bytes); !s) return error_value(s.message);
    val out = ok_value();
    out.set("bytes", bytes_js(bytes));
    return out;
  }

  // Evaluates every frame `repeats` times without copies out; returns frames evaluated (bench).
  double throughput(const std::string& method, int repeats) const {
    pr::PrerollMethod m;
    if (!check(0, method, m)) return 0;
    Vertices X;
    double sink = 0;
    for (int r = 0; r < repeats; ++r)
      for (int f = 0; f <= job_->timing.frames; ++f) {
        job_->frame(f, m, X);
        sink += X(0, 0);
      }
    return sink == sink ? static_cast<double>(repeats) * (job_->timing.frames + 1) : 0;
  }

 private:
  Status check(int f, const std::string& method, pr::PrerollMethod& m) const {
    if (!ready_) return Status::error("the pre-roll is not set up");
    if (!preroll_method(method, m)) return Status::error("method must be poisson or linear, got '" + method + "'");
    if (f < 0 || f > job_->timing.frames)
      return Status::error("frame " + std::to_string(f) + " is outside 0.." + std::to_string(job_->timing.frames));
    return Status::success();
  }
  val obj_bytes(const Vertices& X, const std::string& name) const {
    Asset asset;
    asset.meshes.push_back(mesh_of(X, name));
    std::string text;
    if (Status s = export_obj(asset, text); !s) return error_value(s.message);
    val out = ok_value();
    out.set("bytes", typed_array("Uint8Array", reinterpret_cast<const uint8_t*>(text.data()), text.size()));
    return out;
  }
  Mesh mesh_of(const Vertices& X, const std::string& name) const { return pr::preroll_mesh(X, job_->F, name); }
  std::unique_ptr<pr::PrerollJob> job_ = std::make_unique<pr::PrerollJob>();
  bool ready_ = false;
};

// The generated test tube: { positions, triangles, target } for options
// { radius, length, segments, rings, bend, twist } (degrees).
val prerollTube(const val& o) {
  const auto num = [&](const char* k, double d) { return o[k].isNumber() ? o[k].as<double>() : d; };
  const double length = num("length", 10.0);
  Vertices V, T;
  Faces F;
  pr::make_tube(num("radius", 1.0), length, static_cast<int>(num("segments", 32)), static_cast<int>(num("rings", 48)),
                V, F);
  pr::bend_twist_tube(V, length, num("bend", 0.0), num("twist", 0.0), T);
  val out = ok_value();
  out.set("positions", preroll_positions(V));
  out.set("target", preroll_positions(T));
  out.set("triangles", preroll_triangles(F));
  return out;
}

// The mannequin with its left arm raised overhead by its own skin: { positions, triangles, target }
// for options { degrees = 130 } (shoulder turn up from the A-pose).
val prerollMannequinArm(const val& o) {
  Vertices V, T;
  Faces F;
  if (Status s = pr::mannequin_arm_raise(o["degrees"].isNumber() ? o["degrees"].as<double>() : 130.0, V, F, T); !s)
    return error_value(s.message);
  val out = ok_value();
  out.set("positions", preroll_positions(V));
  out.set("target", preroll_positions(T));
  out.set("triangles", preroll_triangles(F));
  return out;
}

}  // namespace

EMSCRIPTEN_BINDINGS(rigless_preroll) {
  emscripten::class_<PrerollHandle>("PrerollHandle")
      .constructor<>()
      .function("setup", &PrerollHandle::setup)
      .function("info", &PrerollHandle::info)
      .function("frame", &PrerollHandle::frame)
      .function("sequence", &PrerollHandle::sequence)
      .function("propose", &PrerollHandle::propose)
      .function("exportObj", &PrerollHandle::exportObj)
      .function("exportGlb", &PrerollHandle::exportGlb)
      .function("shapeObj", &PrerollHandle::shapeObj)
      .function("throughput", &PrerollHandle::throughput);
  emscripten::function("prerollTube", &prerollTube);
  emscripten::function("prerollMannequinArm", &prerollMannequinArm);
}
