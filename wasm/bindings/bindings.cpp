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

  // format: "glb", "bvh" or "obj"; clip -1 = all clips (GLB) / first clip (BVH); OBJ writes every mesh.
  val exportAs(const std::string& format, int clip) const {
    std::vector<uint8_t> bytes;
    std::string text;
    Status s;
    if (format == "glb") {
      s = export_glb(asset_, clip, bytes);
    } else if (format == "bvh") {
      s = export_bvh(asset_, clip < 0 ? 0 : clip, text);
    } else if (format == "obj") {
      s = export_obj(asset_, text);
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

// ---- IK (issue 3): FABRIK solver handle ------------------------------------------------------
#include <algorithm>
#include <cmath>

#include "../src/ik/fabrik_solver.h"

namespace {

// Builds a skeleton from JS arrays; a cycle in the parents is named as such.
Status skeleton_from_js(const val& names_js, const val& parents_js, const val& rest_js, Skeleton& out) {
  const int n = names_js["length"].as<int>();
  const std::vector<int> parents = emscripten::convertJSArrayToNumberVector<int>(parents_js);
  const std::vector<float> rest = emscripten::convertJSArrayToNumberVector<float>(rest_js);
  if (static_cast<int>(parents.size()) != n || static_cast<int>(rest.size()) != n * 10)
    return Status::error("skeleton: expected #J names, #J parents and #J*10 rest floats (got " + std::to_string(n) +
                         ", " + std::to_string(parents.size()) + ", " + std::to_string(rest.size()) + ")");
  out = Skeleton{};
  for (int j = 0; j < n; ++j) {
    out.names.push_back(names_js[j].as<std::string>());
    out.parents.push_back(parents[j]);
    const float* r = &rest[static_cast<size_t>(j) * 10];
    Transform t;
    t.translation = Vec3(r[0], r[1], r[2]);
    t.rotation = Quat(r[6], r[3], r[4], r[5]);
    t.scale = Vec3(r[7], r[8], r[9]);
    out.rest_local.push_back(t);
  }
  for (int j = 0; j < n; ++j) {
    int p = parents[j];
    for (int steps = 0; p >= 0 && p < n && steps <= n; ++steps) {
      if (p == j) return Status::error("skeleton: cyclic parents: joint '" + out.names[j] + "' is its own ancestor");
      p = parents[p];
    }
  }
  return out.validate();
}

// A skeleton with per-joint limits, solved with FABRIK; JS must call delete().
class IkHandle {
 public:
  // names: #J strings; parents: #J ints (-1 root, parents first); rest: #J*10 restLocal layout.
  val setSkeleton(const val& names, const val& parents, const val& rest) {
    Status s = skeleton_from_js(names, parents, rest, skeleton_);
    limits_.assign(s ? skeleton_.joint_count() : 0, JointLimits{});
    return status_value(s);
  }

  // params: 16 floats [twist?, min, max, swing?, +u, -u, +v, -v, hinge?, ax, ay, az, min, max, lenMin, lenMax].
  val setLimits(int joint, const val& params) {
    if (joint < 0 || joint >= skeleton_.joint_count()) return error_value("limits: joint " + std::to_string(joint) + " is not in the skeleton");
    const std::vector<float> p = emscripten::convertJSArrayToNumberVector<float>(params);
    if (p.size() != 16) return error_value("limits: expected 16 numbers");
    JointLimits l;
    l.twist = p[0] != 0;
    l.twist_min = p[1];
    l.twist_max = p[2];
    l.swing = p[3] != 0;
    l.swing_pos_u = p[4];
    l.swing_neg_u = p[5];
    l.swing_pos_v = p[6];
    l.swing_neg_v = p[7];
    l.hinge = p[8] != 0;
    l.hinge_axis = Vec3(p[9], p[10], p[11]);
    l.hinge_min = p[12];
    l.hinge_max = p[13];
    l.length_min = p[14];
    l.length_max = p[15];
    Status s = l.validate(skeleton_.names[joint]);
    if (s) limits_[joint] = l;
    return status_value(s);
  }

  void clearLimits() { limits_.assign(skeleton_.joint_count(), JointLimits{}); }

  // #J*9 floats: bone axis, u, v of each joint's limit frame (joint's local frame).
  val jointFrames() const {
    std::vector<float> out;
    for (int j = 0; j < skeleton_.joint_count(); ++j) {
      const JointFrame f = joint_frame(skeleton_, j);
      for (const Vec3& v : {f.axis, f.u, f.v}) out.insert(out.end(), {v.x(), v.y(), v.z()});
    }
    return floats(out);
  }

  // effectors: #E joint indices; targets: #E*3 model positions; orientations: #E*4 quaternions
  // xyzw (NaN x = none); chain_roots: #E (-1 = skeleton root); pose: #J*10 local or empty;
  // options: [tolerance, maxIterations, fixedRoot, deadlockWindow, deadlockStep].
  val solve(const val& effectors, const val& targets, const val& orientations, const val& chain_roots, const val& pose,
            const val& options) {
    FabrikSolver job;
    Status s = prepare(pose, options, job);
    if (s) s = parse_effectors(effectors, targets, orientations, chain_roots, job);
    if (s) s = job.run(result_, context_);
    if (!s) return error_value(s.message);
    std::vector<float> local;
    for (const Transform& t : result_.local) push_transform(local, t);
    val out = val::object();
    out.set("ok", true);
    out.set("local", floats(local));
    out.set("modelPositions", to_js("Float32Array", result_.model_positions[0].data(), result_.model_positions.size() * 3));
    out.set("residuals", floats(result_.residuals));
    out.set("iterations", result_.iterations);
    out.set("deadlockRestarts", result_.deadlock_restarts);
    out.set("converged", result_.converged);
    return out;
  }

  // Benchmark loop inside the core: solves one effector towards each of #T targets (#T*3 floats)
  // from the same start pose; returns { ok, solves, iterations, maxResidual, meanResidual }.
  val solveMany(int effector, int chain_root, const val& targets, const val& options) {
    const std::vector<float> t = emscripten::convertJSArrayToNumberVector<float>(targets);
    FabrikSolver job;
    if (Status s = prepare(val::array(), options, job); !s) return error_value(s.message);
    job.effectors.assign(1, IkEffector{});
    job.effectors[0].joint = effector;
    job.effectors[0].chain_root = chain_root;
    double iterations = 0, sum = 0, worst = 0;
    const size_t count = t.size() / 3;
    for (size_t i = 0; i < count; ++i) {
      job.effectors[0].target_model = Vec3(t[3 * i], t[3 * i + 1], t[3 * i + 2]);
      if (Status r = job.run(result_, context_); !r) return error_value(r.message);
      iterations += result_.iterations;
      sum += result_.residuals[0];
      worst = std::max(worst, static_cast<double>(result_.residuals[0]));
    }
    val out = val::object();
    out.set("ok", true);
    out.set("solves", static_cast<double>(count));
    out.set("iterations", count ? iterations / count : 0);
    out.set("meanResidual", count ? sum / count : 0);
    out.set("maxResidual", worst);
    return out;
  }

 private:
  static val status_value(const Status& s) {
    if (!s) return error_value(s.message);
    val out = val::object();
    out.set("ok", true);
    return out;
  }

  // Solver settings and start pose shared by solve() and solveMany().
  Status prepare(const val& pose_js, const val& options_js, FabrikSolver& job) {
    if (skeleton_.joint_count() == 0) return Status::error("IK: no skeleton set");
    const std::vector<float> pose = emscripten::convertJSArrayToNumberVector<float>(pose_js);
    const std::vector<float> opt = emscripten::convertJSArrayToNumberVector<float>(options_js);
    if (opt.size() != 5) return Status::error("IK: expected 5 options");
    job.skeleton = &skeleton_;
    job.limits = &limits_;
    job.tolerance = opt[0];
    job.max_iterations = std::isfinite(opt[1]) ? static_cast<int>(opt[1]) : 0;
    job.fixed_root = opt[2] != 0;
    job.deadlock_window = std::isfinite(opt[3]) ? static_cast<int>(opt[3]) : 0;
    job.deadlock_step = opt[4];
    pose_.clear();
    if (!pose.empty()) {
      if (pose.size() != static_cast<size_t>(skeleton_.joint_count()) * 10)
        return Status::error("IK pose: expected #J*10 floats (restLocal layout)");
      pose_.resize(skeleton_.joint_count());
      for (size_t j = 0; j < pose_.size(); ++j) {
        const float* r = &pose[j * 10];
        pose_[j].translation = Vec3(r[0], r[1], r[2]);
        pose_[j].rotation = Quat(r[6], r[3], r[4], r[5]);
        pose_[j].scale = Vec3(r[7], r[8], r[9]);
      }
      job.pose_local = &pose_;
    }
    return Status::success();
  }

  Status parse_effectors(const val& effectors_js, const val& targets_js, const val& orientations_js,
                         const val& roots_js, FabrikSolver& job) const {
    const std::vector<int> joints = emscripten::convertJSArrayToNumberVector<int>(effectors_js);
    const std::vector<float> targets = emscripten::convertJSArrayToNumberVector<float>(targets_js);
    const std::vector<float> orient = emscripten::convertJSArrayToNumberVector<float>(orientations_js);
    const std::vector<int> roots = emscripten::convertJSArrayToNumberVector<int>(roots_js);
    const size_t e = joints.size();
    if (targets.size() != e * 3) return Status::error("IK: expected #E*3 target floats");
    if (!orient.empty() && orient.size() != e * 4) return Status::error("IK: expected #E*4 orientation floats");
    if (!roots.empty() && roots.size() != e) return Status::error("IK: expected #E chain roots");
    for (size_t i = 0; i < e; ++i) {
      IkEffector eff;
      eff.joint = joints[i];
      eff.target_model = Vec3(targets[3 * i], targets[3 * i + 1], targets[3 * i + 2]);
      if (!orient.empty() && !std::isnan(orient[4 * i])) {
        eff.has_orientation = true;
        eff.orientation_model = Quat(orient[4 * i + 3], orient[4 * i], orient[4 * i + 1], orient[4 * i + 2]);
      }
      if (!roots.empty()) eff.chain_root = roots[i];
      job.effectors.push_back(eff);
    }
    return Status::success();
  }

  Skeleton skeleton_;
  std::vector<JointLimits> limits_;
  std::vector<Transform> pose_;
  FabrikResult result_;
  FabrikContext context_;
};

}  // namespace

EMSCRIPTEN_BINDINGS(rigless_ik) {
  emscripten::class_<IkHandle>("IkHandle")
      .constructor<>()
      .function("setSkeleton", &IkHandle::setSkeleton)
      .function("setLimits", &IkHandle::setLimits)
      .function("clearLimits", &IkHandle::clearLimits)
      .function("jointFrames", &IkHandle::jointFrames)
      .function("solve", &IkHandle::solve)
      .function("solveMany", &IkHandle::solveMany);
}
// ---- end IK ----------------------------------------------------------------------------------
