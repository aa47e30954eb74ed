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

val ok_value() {
  val out = val::object();
  out.set("ok", true);
  return out;
}

/** { ok: true } or { ok: false, error: message }. */
val status_value(const Status& s) { return s ? ok_value() : error_value(s.message); }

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
    return status_value(load_asset(bytes_from_js(bytes), file_name, options, asset_));
  }

  val makeSample(const std::string& name) { return status_value(make_sample(name, asset_)); }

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
      val weights = val::array();  // [{ mesh, targets, weights: Float32Array #frames*#targets }]
      for (const MorphWeights& w : c.morph_weights) {
        val wi = val::object();
        wi.set("mesh", w.mesh);
        wi.set("targets", w.target_count);
        wi.set("weights", floats(w.weights));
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
    val out = ok_value();
    out.set("bytes", to_js("Uint8Array", bytes.data(), bytes.size()));
    return out;
  }

  const Asset& asset() const { return asset_; }
  void set_asset(Asset a) { asset_ = std::move(a); }  // for jobs that make a new asset (terrain)

 private:
  bool has_clip(int clip) const { return clip >= 0 && clip < static_cast<int>(asset_.clips.size()); }
  Asset asset_;
};

val sampleNames() {
  val out = val::array();
  for (const std::string& n : sample_names()) out.call<void>("push", n);
  return out;
}

// Fills `out` with the input's skeleton and meshes and, as its only clip, clip `clip` (name, fps,
// morph weights) holding `local` (Float32Array #frames*#J*10, clipLocal's layout): a clip computed
// by another core (the walk view's adapt worker) shown without reading an exported file back.
val assetWithClipLocal(AssetHandle& out, const AssetHandle& input, int clip, const val& local) {
  const Asset& in = input.asset();
  if (clip < 0 || clip >= static_cast<int>(in.clips.size()))
    return error_value("clip " + std::to_string(clip) + " does not exist (the asset has " + std::to_string(in.clips.size()) + ")");
  Clip c = in.clips[clip];
  const std::vector<float> v = emscripten::convertJSArrayToNumberVector<float>(local);
  if (v.size() != c.local.size() * 10)
    return error_value("clip '" + c.name + "': " + std::to_string(v.size()) + " local values, expected " +
                       std::to_string(c.local.size() * 10) + " (#frames*#joints*10)");
  for (size_t i = 0; i < c.local.size(); ++i) {
    const float* f = &v[i * 10];
    c.local[i].translation = Vec3(f[0], f[1], f[2]);
    c.local[i].rotation = Quat(f[6], f[3], f[4], f[5]);  // w, x, y, z
    c.local[i].scale = Vec3(f[7], f[8], f[9]);
  }
  const Status s = c.validate(in.skeleton);
  if (!s) return error_value(s.message);
  Asset a = in;
  a.clips = {std::move(c)};
  out.set_asset(std::move(a));
  return ok_value();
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
  emscripten::function("assetWithClipLocal", &assetWithClipLocal);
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

// A skeleton with per-joint limits, solved with FABRIK: one-off solves, and one prepared chain
// for many targets (prepareChain). JS must call delete().
class IkHandle {
 public:
  // names: #J strings; parents: #J ints (-1 root, parents first); rest: #J*10 restLocal layout.
  val setSkeleton(const val& names, const val& parents, const val& rest) {
    Status s = skeleton_from_js(names, parents, rest, skeleton_);
    limits_.assign(s ? skeleton_.joint_count() : 0, JointLimits{});
    chain_job_ = FabrikSolver{};
    chain_context_ = FabrikContext{};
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
  // options: [tolerance, maxIterations, fixedRoot, deadlockWindow, deadlockStep, chainPath].
  val solve(const val& effectors, const val& targets, const val& orientations, const val& chain_roots, const val& pose,
            const val& options) {
    FabrikSolver job;
    Status s = prepare(pose, options, job);
    if (s) s = parse_effectors(effectors, targets, orientations, chain_roots, job);
    if (s) s = job.run(result_, context_);
    if (!s) return error_value(s.message);
    std::vector<float> local;
    for (const Transform& t : result_.local) push_transform(local, t);
    val out = ok_value();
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
    if (count > 0) job.effectors[0].target_model = Vec3(t[0], t[1], t[2]);
    if (Status s = job.prepare(context_); !s) return error_value(s.message);  // structure checked once
    for (size_t i = 0; i < count; ++i) {
      job.effectors[0].target_model = Vec3(t[3 * i], t[3 * i + 1], t[3 * i + 2]);
      if (Status r = job.solve_prepared(result_, context_); !r) return error_value(r.message);
      iterations += result_.iterations;
      sum += result_.residuals[0];
      worst = std::max(worst, static_cast<double>(result_.residuals[0]));
    }
    val out = ok_value();
    out.set("solves", static_cast<double>(count));
    out.set("iterations", count ? iterations / count : 0);
    out.set("meanResidual", count ? sum / count : 0);
    out.set("maxResidual", worst);
    return out;
  }

  // Solver settings and start pose from JS, shared by solve(), solveMany() and prepareChain().
  // job.pose_local, when set, points into this handle.
  Status prepare(const val& pose_js, const val& options_js, FabrikSolver& job) {
    if (skeleton_.joint_count() == 0) return Status::error("IK: no skeleton set");
    const std::vector<float> pose = emscripten::convertJSArrayToNumberVector<float>(pose_js);
    const std::vector<float> opt = emscripten::convertJSArrayToNumberVector<float>(options_js);
    if (opt.size() != 6) return Status::error("IK: expected 6 options");
    job.skeleton = &skeleton_;
    job.limits = &limits_;
    job.tolerance = opt[0];
    job.max_iterations = std::isfinite(opt[1]) ? static_cast<int>(opt[1]) : 0;
    job.fixed_root = opt[2] != 0;
    job.deadlock_window = std::isfinite(opt[3]) ? static_cast<int>(opt[3]) : 0;
    job.deadlock_step = opt[4];
    job.chain_path = opt[5] != 0;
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

  // One effector's chain on the solver's chain fast path (limits and start pose copied now), for
  // many targets: per solve only three numbers cross the boundary; results stay in the WASM heap
  // and JS reads them through views (fetched again after prepareChain() or a memory growth).
  // pose: #J*10 local or empty; options as solve()'s. Returns { ok, joints: Int32Array #K }.
  val prepareChain(int effector, int chain_root, const val& pose, const val& options) {
    chain_job_ = FabrikSolver{};
    Status s = prepare(pose, options, chain_job_);
    if (s) {
      chain_limits_ = limits_;
      chain_pose_ = pose_;
      chain_job_.limits = &chain_limits_;
      if (chain_job_.pose_local) chain_job_.pose_local = &chain_pose_;
      chain_job_.effectors.assign(1, IkEffector{});
      chain_job_.effectors[0].joint = effector;
      chain_job_.effectors[0].chain_root = chain_root;
      s = chain_job_.prepare_chain(chain_context_);
    }
    if (!s) return error_value(s.message);
    const int n = skeleton_.joint_count();
    chain_local_.assign(static_cast<size_t>(n) * 10, 0.0f);
    chain_model_.assign(static_cast<size_t>(n) * 3, 0.0f);
    const std::vector<int>& joints = chain_context_.chain_joints();
    val out = ok_value();
    out.set("joints", to_js("Int32Array", joints.data(), joints.size()));
    return out;
  }

  // Solves the prepared chain for one model-space target; returns the residual (metres), or -1
  // if the target is not finite or no chain is prepared. chainResult(): [residual, iterations,
  // deadlockRestarts, converged].
  float solveChain(float x, float y, float z) {
    if (!solve_chain(Vec3(x, y, z))) return -1.0f;
    store_chain_result();
    return chain_result_[0];
  }

  // #count*3 floats in the heap for solveChainBatch(); reallocates, so views must be fetched again.
  val chainBatch(int count) {
    chain_batch_.assign(static_cast<size_t>(std::max(count, 0)) * 3, 0.0f);
    return emscripten::val(emscripten::typed_memory_view(chain_batch_.size(), chain_batch_.data()));
  }

  // Solves towards each target of chainBatch(); chainStats(): [solves, mean iterations, mean
  // residual, max residual]. Returns the number solved, or -1 when a target is not finite.
  int solveChainBatch() {
    const size_t count = chain_batch_.size() / 3;
    double iterations = 0, sum = 0, worst = 0;
    for (size_t i = 0; i < count; ++i) {
      if (!solve_chain(Vec3(chain_batch_[3 * i], chain_batch_[3 * i + 1], chain_batch_[3 * i + 2]))) return -1;
      iterations += chain_out_.iterations;
      sum += chain_out_.residuals[0];
      worst = std::max(worst, static_cast<double>(chain_out_.residuals[0]));
    }
    store_chain_result();
    chain_stats_[0] = static_cast<float>(count);
    chain_stats_[1] = count ? static_cast<float>(iterations / count) : 0.0f;
    chain_stats_[2] = count ? static_cast<float>(sum / count) : 0.0f;
    chain_stats_[3] = static_cast<float>(worst);
    return static_cast<int>(count);
  }

  // Recovers the pose of the last chain solve into chainLocal() (#J*10) and chainModelPositions()
  // (#J*3); returns the residual measured on its FK.
  float chainPose() {
    const float residual = chain_job_.chain_pose(chain_out_, chain_context_);
    for (size_t j = 0; j < chain_out_.local.size() && j * 10 < chain_local_.size(); ++j) {
      const Transform& t = chain_out_.local[j];
      const float v[10] = {t.translation.x(), t.translation.y(), t.translation.z(), t.rotation.x(), t.rotation.y(),
                           t.rotation.z(), t.rotation.w(), t.scale.x(), t.scale.y(), t.scale.z()};
      std::copy(v, v + 10, chain_local_.begin() + j * 10);
      std::copy(chain_out_.model_positions[j].data(), chain_out_.model_positions[j].data() + 3, chain_model_.begin() + j * 3);
    }
    return residual;
  }

  val chainResult() { return view(chain_result_, 4); }
  val chainStats() { return view(chain_stats_, 4); }
  val chainPositions() {
    const std::vector<Vec3>& p = chain_context_.chain_positions();
    return view(p.empty() ? nullptr : p[0].data(), p.size() * 3);
  }
  val chainLocal() { return view(chain_local_.data(), chain_local_.size()); }
  val chainModelPositions() { return view(chain_model_.data(), chain_model_.size()); }

 private:
  static val view(const float* data, size_t count) { return val(emscripten::typed_memory_view(count, data)); }
  Status solve_chain(const Vec3& target) {
    if (chain_job_.effectors.size() != 1) return Status::error("IK chain: not prepared");
    chain_job_.effectors[0].target_model = target;
    return chain_job_.solve_chain(chain_out_, chain_context_);
  }
  void store_chain_result() {
    chain_result_[0] = chain_out_.residuals[0];
    chain_result_[1] = static_cast<float>(chain_out_.iterations);
    chain_result_[2] = static_cast<float>(chain_out_.deadlock_restarts);
    chain_result_[3] = chain_out_.converged ? 1.0f : 0.0f;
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
  // The prepared chain: its solver, copies of the limits and start pose it was prepared with.
  FabrikSolver chain_job_;
  std::vector<JointLimits> chain_limits_;
  std::vector<Transform> chain_pose_;
  FabrikContext chain_context_;
  FabrikResult chain_out_;
  float chain_result_[4] = {0, 0, 0, 0};
  float chain_stats_[4] = {0, 0, 0, 0};
  std::vector<float> chain_batch_, chain_local_, chain_model_;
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
      .function("solveMany", &IkHandle::solveMany)
      .function("prepareChain", &IkHandle::prepareChain)
      .function("solveChain", &IkHandle::solveChain)
      .function("chainBatch", &IkHandle::chainBatch)
      .function("solveChainBatch", &IkHandle::solveChainBatch)
      .function("chainPose", &IkHandle::chainPose)
      .function("chainResult", &IkHandle::chainResult)
      .function("chainStats", &IkHandle::chainStats)
      .function("chainPositions", &IkHandle::chainPositions)
      .function("chainLocal", &IkHandle::chainLocal)
      .function("chainModelPositions", &IkHandle::chainModelPositions);
}
// ---- end IK ----------------------------------------------------------------------------------

// ---- Pre-roll by Poisson shape interpolation (issue 5) ------------------------------------
// A PrerollHandle holds one prepared PrerollJob (factorised once); frames, measures, sequences
// and proposals are read from it. Positions cross as Float32Array #V*3, triangles as
// Uint32Array #F*3; everything returned is a JS-owned copy.
#include <cstdio>
#include <memory>

#include "../src/preroll/check_shapes.h"
#include "../src/preroll/preroll_asset.h"
#include "../src/preroll/preroll_sequence.h"
#include "../src/preroll/mannequin_case.h"
#include "../src/preroll/tube.h"

namespace {

using rigless::preroll::Faces;
using rigless::preroll::Vertices;
namespace pr = rigless::preroll;

Vertices preroll_vertices(const val& array) {
  const std::vector<float> v = emscripten::convertJSArrayToNumberVector<float>(array);
  Vertices out(static_cast<Eigen::Index>(v.size() / 3), 3);
  for (Eigen::Index i = 0; i < out.rows(); ++i) out.row(i) << v[3 * i], v[3 * i + 1], v[3 * i + 2];
  return out;
}
Faces preroll_faces(const val& array) {
  const std::vector<uint32_t> v = emscripten::convertJSArrayToNumberVector<uint32_t>(array);
  Faces out(static_cast<Eigen::Index>(v.size() / 3), 3);
  for (size_t i = 0; i < v.size() / 3 * 3; ++i) out.data()[i] = static_cast<int>(std::min<uint32_t>(v[i], 0x7fffffff));
  return out;
}
val preroll_positions(const Vertices& V) {
  std::vector<float> out(static_cast<size_t>(V.size()));
  for (Eigen::Index i = 0; i < V.size(); ++i) out[i] = static_cast<float>(V.data()[i]);
  return floats(out);
}
val preroll_ok() {
  val out = ok_value();
  return out;
}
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
  val out = preroll_ok();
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
      if (Status s = pr::check_same_topology(job_->neutral, job_->F, job_->target, preroll_faces(o["targetTriangles"]), "target"); !s)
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
          if (Status s = pr::check_same_topology(job_->neutral, job_->F, shape.V, preroll_faces(v["triangles"]), who); !s)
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
    } else
      return error_value("align must be auto, similarity, none or matrix, got '" + align + "'");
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
        if (Status s = pr::check_same_topology(job_->neutral, job_->F, job_->shot_next, preroll_faces(o["shotNextTriangles"]), "the shot's next frame"); !s)
          return error_value(s.message);
      if (!o["shotStep"].isUndefined()) job_->shot_step = o["shotStep"].isNumber() ? o["shotStep"].as<double>() : -1.0;
      if (!integer("matchFrames", 8, job_->match_frames)) return error_value(error);
    }
    if (Status s = job_->prepare(); !s) return error_value(s.message);
    ready_ = true;
    return preroll_ok();
  }

  // { alignment (16, column-major), factorSeconds, keyFrames, closed, vertices, triangles, nearPi: [...] }
  val info() const {
    if (!ready_) return error_value("the pre-roll is not set up");
    val out = preroll_ok();
    const Eigen::Matrix4f m = job_->alignment.matrix().cast<float>();
    out.set("alignment", to_js("Float32Array", m.data(), 16));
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
      const float c[3] = {float(r.centre.x()), float(r.centre.y()), float(r.centre.z())};
      n.set("centre", to_js("Float32Array", c, 3));
      n.set("faces", to_js("Uint32Array", r.faces.data(), r.faces.size()));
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
    val out = preroll_ok();
    out.set("measures", measures_value(job_->measure(f, X, &dev)));
    out.set("positions", preroll_positions(X));
    const Eigen::VectorXf devf = dev.cast<float>();
    out.set("faceDeviation", to_js("Float32Array", devf.data(), static_cast<size_t>(devf.size())));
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
    val out = preroll_ok();
    out.set("positions", floats(all));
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
      c.set("faces", to_js("Uint32Array", r.faces.data(), r.faces.size()));
      const float centre[3] = {float(r.centre.x()), float(r.centre.y()), float(r.centre.z())};
      c.set("centre", to_js("Float32Array", centre, 3));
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
    val out = preroll_ok();
    out.set("bytes", to_js("Uint8Array", bytes.data(), bytes.size()));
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
    val out = preroll_ok();
    out.set("bytes", to_js("Uint8Array", reinterpret_cast<const uint8_t*>(text.data()), text.size()));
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
  pr::make_tube(num("radius", 1.0), length, static_cast<int>(num("segments", 32)), static_cast<int>(num("rings", 48)), V, F);
  pr::bend_twist_tube(V, length, num("bend", 0.0), num("twist", 0.0), T);
  val out = preroll_ok();
  out.set("positions", preroll_positions(V));
  out.set("target", preroll_positions(T));
  std::vector<uint32_t> tri(F.data(), F.data() + F.size());
  out.set("triangles", to_js("Uint32Array", tri.data(), tri.size()));
  return out;
}

// The mannequin with its left arm raised overhead by its own skin: { positions, triangles, target }
// for options { degrees = 130 } (shoulder turn up from the A-pose).
val prerollMannequinArm(const val& o) {
  Vertices V, T;
  Faces F;
  if (Status s = pr::mannequin_arm_raise(o["degrees"].isNumber() ? o["degrees"].as<double>() : 130.0, V, F, T); !s)
    return error_value(s.message);
  val out = preroll_ok();
  out.set("positions", preroll_positions(V));
  out.set("target", preroll_positions(T));
  std::vector<uint32_t> tri(F.data(), F.data() + F.size());
  out.set("triangles", to_js("Uint32Array", tri.data(), tri.size()));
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
// ---- end of pre-roll ----------------------------------------------------------------------

// ---- terrain adaptation (issue 4): ground, capture floor, contacts, root spring, adapt -------
// Grounds live in a GroundHandle; clips come from AssetHandles. Parameters cross as one object
// keyed by the names of wasm/js/params/terrain.mjs; results are JS-owned copies.
#include "../src/ground/ground.h"
#include "../src/ground/presets.h"
#include "../src/terrain/adapt.h"
#include "../src/terrain/hip_target.h"
#include "../src/terrain/motion.h"
#include "../src/terrain/placement.h"
#include "../src/terrain/root_projection.h"
#include "../src/terrain/spring.h"

namespace {

float num(const val& o, const char* key, float fallback) {
  if (o.isUndefined() || o.isNull()) return fallback;
  const val v = o[key];
  return v.isNumber() ? v.as<float>() : fallback;
}
int integer(const val& o, const char* key, int fallback) { return static_cast<int>(std::lround(num(o, key, fallback))); }
std::string text(const val& o, const char* key, const std::string& fallback) {
  if (o.isUndefined() || o.isNull()) return fallback;
  const val v = o[key];
  return v.isString() ? v.as<std::string>() : fallback;
}
std::vector<float> float_array(const val& v) {
  return v.isUndefined() || v.isNull() ? std::vector<float>{} : emscripten::convertJSArrayToNumberVector<float>(v);
}
val vec3_js(const Vec3& v) {
  val out = val::array();
  for (int a = 0; a < 3; ++a) out.call<void>("push", v[a]);
  return out;
}
val vec3s_js(const std::vector<Vec3>& v) { return to_js("Float32Array", v.empty() ? nullptr : v[0].data(), v.size() * 3); }

TerrainParams terrain_params(const val& o) {
  TerrainParams p;
  p.speed_threshold = num(o, "speedThreshold", p.speed_threshold);
  p.height_threshold = num(o, "heightThreshold", p.height_threshold);
  p.median_window = integer(o, "medianWindow", p.median_window);
  const std::string level = text(o, "floorLevel", "file");
  p.floor_level = level == "contacts" ? FloorLevel::contacts : level == "height" ? FloorLevel::height : FloorLevel::file;
  p.floor_height = num(o, "floorHeight", p.floor_height);
  p.root_halflife = num(o, "rootHalflife", p.root_halflife);
  p.hip_halflife = num(o, "hipHalflife", p.hip_halflife);
  p.blend_in = integer(o, "blendIn", p.blend_in);
  p.blend_out = integer(o, "blendOut", p.blend_out);
  p.clearance = num(o, "clearance", p.clearance);
  p.stretch_min = num(o, "stretchMin", p.stretch_min);
  p.stretch_max = num(o, "stretchMax", p.stretch_max);
  if (!(o.isUndefined() || o.isNull()) && o["balance"].isTrue()) p.balance = true;
  if (!(o.isUndefined() || o.isNull()) && o["balance"].isFalse()) p.balance = false;
  p.balance_gain = num(o, "balanceGain", p.balance_gain);
  p.forward_speed = num(o, "forwardSpeed", p.forward_speed);
  if (!(o.isUndefined() || o.isNull()) && o["autoForward"].isTrue()) p.auto_forward = true;
  if (!(o.isUndefined() || o.isNull()) && o["autoForward"].isFalse()) p.auto_forward = false;
  p.ray_window_above = num(o, "rayWindowAbove", p.ray_window_above);
  p.ray_window_below = num(o, "rayWindowBelow", p.ray_window_below);
  p.ray_direction = Vec3(num(o, "rayDirectionX", 0), num(o, "rayDirectionY", -1), num(o, "rayDirectionZ", 0));
  p.ik_tolerance = num(o, "ikTolerance", p.ik_tolerance);
  p.ik_iterations = integer(o, "ikIterations", p.ik_iterations);
  p.ik_deadlock_step = num(o, "ikDeadlockStep", p.ik_deadlock_step);
  return p;
}

const char* floor_level_name(FloorLevel l) {
  return l == FloorLevel::file ? "file" : l == FloorLevel::contacts ? "contacts" : "height";
}

val terrain_params_js(const TerrainParams& p) {
  val o = val::object();
  o.set("speedThreshold", p.speed_threshold);
  o.set("heightThreshold", p.height_threshold);
  o.set("medianWindow", p.median_window);
  o.set("floorLevel", std::string(floor_level_name(p.floor_level)));
  o.set("floorHeight", p.floor_height);
  o.set("rootHalflife", p.root_halflife);
  o.set("hipHalflife", p.hip_halflife);
  o.set("blendIn", p.blend_in);
  o.set("blendOut", p.blend_out);
  o.set("clearance", p.clearance);
  o.set("stretchMin", p.stretch_min);
  o.set("stretchMax", p.stretch_max);
  o.set("balance", p.balance);
  o.set("balanceGain", p.balance_gain);
  o.set("forwardSpeed", p.forward_speed);
  o.set("autoForward", p.auto_forward);
  o.set("rayWindowAbove", p.ray_window_above);
  o.set("rayWindowBelow", p.ray_window_below);
  o.set("rayDirectionX", p.ray_direction.x());
  o.set("rayDirectionY", p.ray_direction.y());
  o.set("rayDirectionZ", p.ray_direction.z());
  o.set("ikTolerance", p.ik_tolerance);
  o.set("ikIterations", p.ik_iterations);
  o.set("ikDeadlockStep", p.ik_deadlock_step);
  return o;
}

std::vector<FootSpec> foot_specs(const val& a) {
  std::vector<FootSpec> out;
  if (a.isUndefined() || a.isNull()) return out;
  for (int i = 0; i < a["length"].as<int>(); ++i)
    out.push_back({text(a[i], "ankle", ""), text(a[i], "heel", ""), text(a[i], "ball", ""), text(a[i], "toe", "")});
  return out;
}

std::vector<ContactTag> contact_tags(const val& a) {
  std::vector<ContactTag> out;
  if (a.isUndefined() || a.isNull()) return out;
  for (int i = 0; i < a["length"].as<int>(); ++i) {
    ContactTag t;
    t.point = integer(a[i], "point", -1);
    t.first = integer(a[i], "first", 0);
    t.last = integer(a[i], "last", -1);
    t.down = !a[i]["down"].isFalse();
    out.push_back(t);
  }
  return out;
}

GroundPreset ground_preset(const val& o) {
  GroundPreset p;
  p.kind = text(o, "kind", p.kind);
  const std::vector<float> origin = o["origin"].isUndefined() ? std::vector<float>{} : float_array(o["origin"]);
  if (origin.size() == 3) p.origin = Vec3(origin[0], origin[1], origin[2]);
  p.heading = num(o, "heading", p.heading);
  p.extent = num(o, "extent", p.extent);
  p.riser = num(o, "riser", p.riser);
  p.tread = num(o, "tread", p.tread);
  p.count = integer(o, "count", p.count);
  p.slope_degrees = num(o, "slopeDegrees", p.slope_degrees);
  p.slope_length = num(o, "slopeLength", p.slope_length);
  p.amplitude = num(o, "amplitude", p.amplitude);
  p.wavelength = num(o, "wavelength", p.wavelength);
  p.spacing = num(o, "spacing", p.spacing);
  return p;
}

// A ground to adapt to, with its bounding-volume tree; JS must call delete().
class GroundHandle {
 public:
  val fromAsset(const AssetHandle& asset, const std::string& what) {
    return status_value(make_ground(asset.asset().meshes, what, ground_));
  }
  val fromPreset(const val& preset) {
    Mesh m;
    Status s = make_preset_ground(ground_preset(preset), m);
    if (s) s = make_ground({m}, "ground preset " + m.name, ground_);
    return status_value(s);
  }
  // heights: Float32Array #nx*#nz, row-major along x.
  val fromHeightField(const val& heights, int nx, int nz, float x0, float z0, float dx, float dz) {
    return status_value(make_height_field_ground(float_array(heights), nx, nz, x0, z0, dx, dz, ground_));
  }
  int triangleCount() const { return static_cast<int>(ground_.triangles.size()); }
  int nodeCount() const { return static_cast<int>(ground_.tree.nodes.size()); }
  // points: Float32Array #N*3 → { hit: Uint8Array #N, points, normals: Float32Array #N*3, nodesVisited: Int32Array #N }
  val project(const val& points_js, const val& options) const {
    const std::vector<float> pts = float_array(points_js);
    ProjectOptions o;
    o.direction = Vec3(num(options, "x", 0), num(options, "y", -1), num(options, "z", 0));
    o.window_above = num(options, "above", o.window_above);
    o.window_below = num(options, "below", o.window_below);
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
    out.set("hit", to_js("Uint8Array", hit.data(), n));
    out.set("points", floats(out_p));
    out.set("normals", floats(out_n));
    out.set("nodesVisited", to_js("Int32Array", visited.data(), n));
    return out;
  }
  // { positions: Float32Array #V*3, indices: Uint32Array #F*3 } for drawing.
  val mesh() const {
    val out = val::object();
    out.set("positions", vec3s_js(ground_.positions));
    out.set("indices", to_js("Uint32Array", ground_.triangles.empty() ? nullptr : ground_.triangles[0].data(),
                             ground_.triangles.size() * 3));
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
  floor.set("level", std::string(floor_level_name(an.floor.level)));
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
  val notes = val::array();
  for (const std::string& n : an.feet.notes) notes.call<void>("push", n);
  out.set("notes", notes);
  return out;
}

const Clip* clip_of(const AssetHandle& asset, int clip) {
  const Asset& a = asset.asset();
  return clip >= 0 && clip < static_cast<int>(a.clips.size()) ? &a.clips[clip] : nullptr;
}

val terrainDefaults() { return terrain_params_js(TerrainParams{}); }

val terrainSpring(const val& values, float halflife, float fps) {
  std::vector<float> out;
  spring_filter(float_array(values), halflife, 1.0f / fps, out);
  return floats(out);
}

val terrainAnalyse(const AssetHandle& asset, int clip, const val& params, const val& feet, const val& tags) {
  const Clip* c = clip_of(asset, clip);
  if (!c) return error_value("terrain: the asset has no clip " + std::to_string(clip));
  TerrainAnalysis an;
  const Status s = analyse_clip(asset.asset().skeleton, *c, terrain_params(params), foot_specs(feet), contact_tags(tags), an);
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
  out.set("offsets", floats(offsets));
  out.set("hip", vec3s_js(hip));
  out.set("framesWithoutGround", static_cast<int>(missed.size()));
  return out;
}

// Stage 6 alone. sockets, targets: Float32Array #L*#frames*3; radius: #L; bent: #L*#frames the
// input's socket-ankle distances (empty: the straight legs'); max_accel m/frame^2 (<= 0: none).
val terrainHipOffsets(const val& sockets_js, const val& targets_js, const val& radius_js, const val& bent_js, float halflife,
                      float fps, float max_accel) {
  const std::vector<float> s = float_array(sockets_js), t = float_array(targets_js), radius = float_array(radius_js),
                           bent = float_array(bent_js);
  const size_t L = radius.size();
  if (!L || s.size() != t.size() || s.size() % (3 * L)) return error_value("hip offsets: expected #L*#frames*3 sockets and targets");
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
  val r = val::object();
  r.set("ok", true);
  r.set("offsets", vec3s_js(out));
  return r;
}

// Lays a preset along the clip's walk: returns the preset with origin and heading set.
val terrainPlacePreset(const AssetHandle& asset, int clip, const val& preset, float ahead) {
  const Clip* c = clip_of(asset, clip);
  if (!c) return error_value("terrain: the asset has no clip " + std::to_string(clip));
  TerrainAnalysis an;
  const Status s = analyse_clip(asset.asset().skeleton, *c, TerrainParams{}, {}, {}, an);
  if (!s) return error_value(s.message);
  ClipMotion m;
  evaluate_motion(asset.asset().skeleton, *c, m);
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
  o.set("rootOffset", floats(r.root_offset));
  o.set("forwardVelocity", vec3_js(r.forward_velocity));
  o.set("hipOffset", vec3s_js(r.hip_offset));
  val targets = val::array(), pivots = val::array();
  for (size_t l = 0; l < r.ankle_target.size(); ++l) {
    targets.call<void>("push", vec3s_js(r.ankle_target[l]));
    pivots.call<void>("push", to_js("Int32Array", r.pivot[l].data(), r.pivot[l].size()));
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

}  // namespace

EMSCRIPTEN_BINDINGS(rigless_terrain) {
  emscripten::class_<GroundHandle>("GroundHandle")
      .constructor<>()
      .function("fromAsset", &GroundHandle::fromAsset)
      .function("fromPreset", &GroundHandle::fromPreset)
      .function("fromHeightField", &GroundHandle::fromHeightField)
      .function("triangleCount", &GroundHandle::triangleCount)
      .function("nodeCount", &GroundHandle::nodeCount)
      .function("project", &GroundHandle::project)
      .function("mesh", &GroundHandle::mesh);
  emscripten::function("terrainDefaults", &terrainDefaults);
  emscripten::function("terrainSpring", &terrainSpring);
  emscripten::function("terrainAnalyse", &terrainAnalyse);
  emscripten::function("terrainRootOffsets", &terrainRootOffsets);
  emscripten::function("terrainHipOffsets", &terrainHipOffsets);
  emscripten::function("terrainPlacePreset", &terrainPlacePreset);
  emscripten::function("terrainAdapt", &terrainAdapt);
}
// ---- end of terrain adaptation ----------------------------------------------------------

// ---- auto-rig (issue 6): Skeleton Rest / Pose, pose tools, bone heat, skinning -------------
#include "../src/autorig/bone_heat.h"
#include "../src/autorig/pose_tools.h"
#include "../src/autorig/skeleton_pose.h"
#include "../src/autorig/skeleton_rest.h"
#include "../src/autorig/skinning.h"

namespace {

namespace ar = rigless::autorig;

std::vector<Vec3> autorig_vec3(const val& array) {
  const std::vector<float> f = emscripten::convertJSArrayToNumberVector<float>(array);
  std::vector<Vec3> out(f.size() / 3);
  for (size_t i = 0; i < out.size(); ++i) out[i] = Vec3(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
  return out;
}
val autorig_floats(const std::vector<Vec3>& v) { return to_js("Float32Array", v.empty() ? nullptr : v[0].data(), v.size() * 3); }
val autorig_pose_js(const std::vector<Transform>& local) {
  std::vector<float> out;
  for (const Transform& t : local) push_transform(out, t);
  return floats(out);
}
// #J*10 floats (as restLocal) -> transforms; false on a wrong size or non-finite value.
bool autorig_pose_cpp(const std::vector<float>& f, size_t offset, int joints, std::vector<Transform>& out) {
  if (f.size() < offset + static_cast<size_t>(joints) * 10) return false;
  out.resize(joints);
  for (int j = 0; j < joints; ++j) {
    const float* p = f.data() + offset + 10 * j;
    for (int k = 0; k < 10; ++k)
      if (!std::isfinite(p[k])) return false;
    out[j].translation = Vec3(p[0], p[1], p[2]);
    out[j].rotation = Quat(p[6], p[3], p[4], p[5]).normalized();
    out[j].scale = Vec3(p[7], p[8], p[9]);
  }
  return true;
}

// A rig built from one rest mesh; every later call (pose, weights, deform, export) uses it.
class AutoRigHandle {
 public:
  // positions  #V*3 model space; indices  #F*3.
  val build(const val& positions, const val& indices) {
    rest_ = autorig_vec3(positions);
    const std::vector<uint32_t> idx = emscripten::convertJSArrayToNumberVector<uint32_t>(indices);
    triangles_.resize(idx.size() / 3);
    for (size_t f = 0; f < triangles_.size(); ++f) triangles_[f] = {idx[3 * f], idx[3 * f + 1], idx[3 * f + 2]};
    ar::SkeletonRestJob job;
    job.positions = rest_;
    job.triangles = triangles_;
    weights_ = {};
    const Status s = job.run(rig_);
    built_ = s.ok;
    return status_value(s);
  }

  // { names, parents, positions #J*3, tips #J*3, restLocal #J*10, up, facing, left, height, notes }
  val skeleton() const {
    val out = ok_value();
    val names = val::array(), parents = val::array(), notes = val::array();
    for (int j = 0; j < rig_.skeleton.joint_count(); ++j) {
      names.call<void>("push", rig_.skeleton.names[j]);
      parents.call<void>("push", rig_.skeleton.parents[j]);
    }
    for (const std::string& n : rig_.notes) notes.call<void>("push", n);
    out.set("names", names);
    out.set("parents", parents);
    out.set("positions", autorig_floats(rig_.joints_model));
    out.set("tips", autorig_floats(rig_.tips_model));
    out.set("restLocal", autorig_pose_js(rig_.skeleton.rest_local));
    out.set("up", autorig_floats({rig_.frame.up}));
    out.set("facing", autorig_floats({rig_.frame.facing}));
    out.set("left", autorig_floats({rig_.frame.left}));
    out.set("height", rig_.frame.height);
    out.set("notes", notes);
    return out;
  }

  // [{ joint, purpose, faces: Uint32Array (welded triangles cut), points: Float32Array #*3 }]
  val rings() const {
    val out = val::array();
    std::vector<Vec3> pts;
    for (const ar::RecordedRing& r : rig_.rings) {
      val o = val::object();
      o.set("joint", r.joint < 0 ? std::string() : rig_.skeleton.names[r.joint]);
      o.set("purpose", r.purpose);
      o.set("closed", r.ring.closed);
      o.set("faces", to_js("Uint32Array", r.ring.faces.data(), r.ring.faces.size()));
      ar::ring_points(r.ring, rig_.body.positions, pts);
      o.set("points", autorig_floats(pts));
      out.call<void>("push", o);
    }
    return out;
  }

  // Skeleton Pose from a posed mesh of the rest mesh's topology: { ok, local #J*10, positions #J*3 }.
  val pose(const val& positions) const {
    if (!built_) return error_value("no rest skeleton yet (build first)");
    ar::SkeletonPoseJob job;
    job.rig = &rig_;
    job.positions = autorig_vec3(positions);
    ar::PosedSkeleton posed;
    const Status s = job.run(posed);
    if (!s) return error_value(s.message);
    val out = ok_value();
    out.set("local", autorig_pose_js(posed.local));
    out.set("positions", autorig_floats(posed.joints_model));
    return out;
  }

  // Bone-heat weights: { ok, joints Uint16Array #V*4, weights Float32Array #V*4 }.
  val weights() {
    const Status s = ensure_weights();
    if (!s) return error_value(s.message);
    val out = ok_value();
    out.set("joints", to_js("Uint16Array", weights_.joints[0].data(), weights_.joints.size() * 4));
    out.set("weights", to_js("Float32Array", weights_.weights[0].data(), weights_.weights.size() * 4));
    return out;
  }

  // Mesh Deform of one pose (#J*10 local) by "linear" or "dq" skinning: { ok, positions #V*3 }.
  val deform(const val& local, const std::string& method) {
    std::vector<Transform> pose;
    if (!autorig_pose_cpp(emscripten::convertJSArrayToNumberVector<float>(local), 0, rig_.skeleton.joint_count(), pose))
      return error_value("a pose needs " + std::to_string(rig_.skeleton.joint_count()) + " x 10 finite numbers");
    if (method != "linear" && method != "dq") return error_value("unknown skinning method '" + method + "' (linear or dq)");
    const Status s = ensure_weights();
    if (!s) return error_value(s.message);
    std::vector<Mat4> skin;
    std::vector<Vec3> out_positions;
    ar::skin_matrices(rig_.skeleton, pose, skin);
    ar::skin_mesh(rest_, weights_, skin, method == "dq" ? ar::SkinMethod::dual_quaternion : ar::SkinMethod::linear,
                  out_positions);
    val out = ok_value();
    out.set("positions", autorig_floats(out_positions));
    return out;
  }

  // Pose Interpolate: #count*J*10 local poses from a to b (the key frames are evenly spaced).
  val interpolate(const val& a, const val& b, int count) const {
    const int J = rig_.skeleton.joint_count();
    std::vector<Transform> pa, pb;
    if (!autorig_pose_cpp(emscripten::convertJSArrayToNumberVector<float>(a), 0, J, pa) ||
        !autorig_pose_cpp(emscripten::convertJSArrayToNumberVector<float>(b), 0, J, pb))
      return error_value("a pose needs " + std::to_string(J) + " x 10 finite numbers");
    std::vector<ar::KeyPose> keys;
    ar::pose_interpolate(pa, pb, count, 1.0f, keys);
    std::vector<float> f;
    for (const ar::KeyPose& k : keys)
      for (const Transform& t : k.local) push_transform(f, t);
    val out = ok_value();
    out.set("poses", floats(f));
    return out;
  }

  // The pose at `frame` between key poses (#K frames ascending, #K*J*10 local poses).
  val sampleKeys(const val& frames, const val& poses, float frame) const {
    const int J = rig_.skeleton.joint_count();
    const std::vector<float> fr = emscripten::convertJSArrayToNumberVector<float>(frames);
    const std::vector<float> ps = emscripten::convertJSArrayToNumberVector<float>(poses);
    std::vector<ar::KeyPose> keys(fr.size());
    for (size_t k = 0; k < keys.size(); ++k) {
      keys[k].frame = fr[k];
      if (!autorig_pose_cpp(ps, k * J * 10, J, keys[k].local) || (k && !(fr[k] >= fr[k - 1])))
        return error_value("key pose " + std::to_string(k) + " is malformed or out of frame order");
    }
    std::vector<Transform> out_pose;
    ar::sample_key_poses(keys, frame, out_pose);
    val out = ok_value();
    out.set("local", autorig_pose_js(out_pose));
    return out;
  }

  // Pose Fix: turns `joint` of a pose by the quaternion (x, y, z, w) in its own frame.
  val fix(const val& local, const std::string& joint, float x, float y, float z, float w) const {
    std::vector<Transform> pose;
    if (!autorig_pose_cpp(emscripten::convertJSArrayToNumberVector<float>(local), 0, rig_.skeleton.joint_count(), pose))
      return error_value("a pose needs " + std::to_string(rig_.skeleton.joint_count()) + " x 10 finite numbers");
    const int j = rig_.skeleton.find(joint);
    if (j < 0) return error_value("no joint named '" + joint + "'");
    const Quat q = Quat(w, x, y, z);
    if (!q.coeffs().allFinite() || q.norm() < 1e-6f) return error_value("the rotation is not a quaternion");
    ar::pose_fix(pose, j, q.normalized());
    val out = ok_value();
    out.set("local", autorig_pose_js(pose));
    return out;
  }

  // GLB of the rest mesh skinned to the skeleton, with the #F*J*10 frames (may be empty) as a clip.
  val exportGlb(const val& frames, float fps, const std::string& clip_name) {
    const Status s = ensure_weights();
    if (!s) return error_value(s.message);
    const int J = rig_.skeleton.joint_count();
    const std::vector<float> f = emscripten::convertJSArrayToNumberVector<float>(frames);
    if (f.size() % (J * 10)) return error_value("frames must hold whole poses of " + std::to_string(J) + " x 10 numbers");
    if (!(fps > 0) || !std::isfinite(fps)) return error_value("fps must be positive");
    Asset asset;
    asset.source_format = "autorig";
    asset.skeleton = rig_.skeleton;
    Mesh mesh;
    mesh.name = "autorig";
    mesh.positions = rest_;
    mesh.triangles = triangles_;
    mesh.skin_joints = weights_.joints;
    mesh.skin_weights = weights_.weights;
    std::vector<Mat4> rest_model;
    local_to_model(rig_.skeleton, rig_.skeleton.rest_local, rest_model);
    for (const Mat4& m : rest_model) mesh.inverse_bind.push_back(m.inverse());
    asset.meshes.push_back(std::move(mesh));
    const int count = static_cast<int>(f.size() / (J * 10));
    if (count) {
      Clip clip;
      clip.name = clip_name;
      clip.fps = fps;
      clip.resize(count, J);
      std::vector<Transform> pose;
      for (int k = 0; k < count; ++k) {
        if (!autorig_pose_cpp(f, static_cast<size_t>(k) * J * 10, J, pose)) return error_value("frame " + std::to_string(k) + " has a non-finite value");
        for (int j = 0; j < J; ++j) clip.at(k, j) = pose[j];
      }
      asset.clips.push_back(std::move(clip));
    }
    Status v = asset.validate();
    std::vector<uint8_t> bytes;
    if (v) v = export_glb(asset, -1, bytes);
    if (!v) return error_value(v.message);
    val out = ok_value();
    out.set("bytes", to_js("Uint8Array", bytes.data(), bytes.size()));
    return out;
  }

 private:
  Status ensure_weights() {
    if (!built_) return Status::error("no rest skeleton yet (build first)");
    if (!weights_.joints.empty()) return Status::success();
    ar::BoneHeatJob job;
    job.rig = &rig_;
    return job.run(weights_);
  }
  std::vector<Vec3> rest_;
  std::vector<ar::Triangle> triangles_;
  ar::AutoRig rig_;
  ar::SkinWeights weights_;
  bool built_ = false;
};

// Linear-blend skinning of any skinned mesh (an imported character at a clip frame):
// positions #V*3, joints #V*4, weights #V*4, skin #J*16 column-major model(pose) * inverse bind.
val autorigSkin(const val& positions, const val& joints, const val& weights, const val& skin, const std::string& method) {
  const std::vector<Vec3> rest = autorig_vec3(positions);
  const std::vector<uint16_t> js = emscripten::convertJSArrayToNumberVector<uint16_t>(joints);
  const std::vector<float> ws = emscripten::convertJSArrayToNumberVector<float>(weights);
  const std::vector<float> ms = emscripten::convertJSArrayToNumberVector<float>(skin);
  if (js.size() != rest.size() * 4 || ws.size() != rest.size() * 4 || ms.size() % 16)
    return error_value("skinning needs 4 joints and 4 weights per vertex and 16 numbers per matrix");
  ar::SkinWeights w;
  w.joints.resize(rest.size());
  w.weights.resize(rest.size());
  const size_t nj = ms.size() / 16;
  for (size_t i = 0; i < rest.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      w.joints[i][k] = js[4 * i + k];
      w.weights[i][k] = ws[4 * i + k];
      if (w.weights[i][k] != 0 && w.joints[i][k] >= nj) return error_value("vertex " + std::to_string(i) + " uses a missing joint");
    }
  std::vector<Mat4> m(nj);
  for (size_t j = 0; j < nj; ++j) m[j] = Eigen::Map<const Mat4>(ms.data() + 16 * j);
  std::vector<Vec3> out_positions;
  ar::skin_mesh(rest, w, m, method == "dq" ? ar::SkinMethod::dual_quaternion : ar::SkinMethod::linear, out_positions);
  val out = ok_value();
  out.set("positions", autorig_floats(out_positions));
  return out;
}

}  // namespace

EMSCRIPTEN_BINDINGS(rigless_autorig) {
  emscripten::class_<AutoRigHandle>("AutoRigHandle")
      .constructor<>()
      .function("build", &AutoRigHandle::build)
      .function("skeleton", &AutoRigHandle::skeleton)
      .function("rings", &AutoRigHandle::rings)
      .function("pose", &AutoRigHandle::pose)
      .function("weights", &AutoRigHandle::weights)
      .function("deform", &AutoRigHandle::deform)
      .function("interpolate", &AutoRigHandle::interpolate)
      .function("sampleKeys", &AutoRigHandle::sampleKeys)
      .function("fix", &AutoRigHandle::fix)
      .function("exportGlb", &AutoRigHandle::exportGlb);
  emscripten::function("autorigSkin", &autorigSkin);
}
// ---- end of auto-rig -----------------------------------------------------------------------

// ---- input limits (issue 7): the numbers of src/core/limits.h, for the CLI and the page -----
#include "../src/core/limits.h"

namespace {
emscripten::val coreLimits() {
  namespace L = rigless::limits;
  emscripten::val o = emscripten::val::object();
  o.set("fileBytes", double(L::kFileBytes));
  o.set("vertices", double(L::kVertices));
  o.set("triangles", double(L::kTriangles));
  o.set("frames", double(L::kFrames));
  o.set("joints", double(L::kJoints));
  o.set("clipTransforms", double(L::kClipTransforms));
  o.set("accessorElements", double(L::kAccessorElements));
  o.set("linkChars", double(L::kLinkChars));
  return o;
}
}  // namespace

EMSCRIPTEN_BINDINGS(rigless_limits) { emscripten::function("coreLimits", &coreLimits); }
// ---- end of input limits ------------------------------------------------------------------

// ---- heap in use (issue 7, memory): dlmalloc's mallinfo, for leak tests ------------------
#include <malloc.h>

namespace {
// { allocated: bytes in live malloc blocks, footprint: bytes malloc holds from sbrk }.
emscripten::val coreHeap() {
  const struct mallinfo m = mallinfo();
  emscripten::val o = emscripten::val::object();
  o.set("allocated", double(m.uordblks));
  o.set("footprint", double(m.arena));
  return o;
}
}  // namespace

EMSCRIPTEN_BINDINGS(rigless_memory) { emscripten::function("coreHeap", &coreHeap); }
// ---- end of heap in use -------------------------------------------------------------------

// ---- crowd placement (issue 7, batch): one agent's clip moved, turned and delayed ----------
#include "../src/terrain/place_clip.h"

namespace {
// Fills `out` with the input's skeleton and meshes and clip `clip` placed by
// { x, z, heading (degrees), offset (frames), frames (-1 = input + offset) }
// → { ok, startInput: [x, y, z], headingInput (degrees), firstFrame, inPlace }.
val terrainPlaceClip(AssetHandle& out, const AssetHandle& input, int clip, const val& placement) {
  PlaceClipJob job;
  job.input = &input.asset();
  job.clip_index = clip;
  job.x = num(placement, "x", 0.0f);
  job.z = num(placement, "z", 0.0f);
  job.heading_degrees = num(placement, "heading", 0.0f);
  job.offset = integer(placement, "offset", 0);
  job.frames = integer(placement, "frames", -1);
  Clip placed;
  PlaceClipReport r;
  const Status s = job.run(placed, r);
  if (!s) return error_value(s.message);
  Asset a = input.asset();
  a.clips = {std::move(placed)};
  out.set_asset(std::move(a));
  val o = val::object();
  o.set("ok", true);
  o.set("startInput", vec3_js(r.start_input));
  o.set("headingInput", r.heading_input);
  o.set("firstFrame", r.first_frame);
  o.set("inPlace", r.in_place);
  return o;
}
}  // namespace

EMSCRIPTEN_BINDINGS(rigless_crowd) { emscripten::function("terrainPlaceClip", &terrainPlaceClip); }
// ---- end of crowd placement ----------------------------------------------------------------
