// Inverse kinematics: FABRIK over a skeleton with per-joint limits (IkHandle): one-off solves,
// and one prepared chain whose results stay in the WASM heap for many targets (prepareChain).
#include <emscripten/bind.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../src/ik/fabrik_solver.h"
#include "marshal.h"

using namespace rigless;
using namespace rigless::bindings;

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
    out.rest_local.push_back(transform_from(&rest[static_cast<size_t>(j) * 10]));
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
    if (joint < 0 || joint >= skeleton_.joint_count())
      return error_value("limits: joint " + std::to_string(joint) + " is not in the skeleton");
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
    return floats_js(out);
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
    val out = ok_value();
    out.set("local", transforms_js(result_.local));
    out.set("modelPositions", vec3s_js(result_.model_positions));
    out.set("residuals", floats_js(result_.residuals));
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
      for (size_t j = 0; j < pose_.size(); ++j) pose_[j] = transform_from(&pose[j * 10]);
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
    out.set("joints", typed_array("Int32Array", joints.data(), joints.size()));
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
                           t.rotation.z(),    t.rotation.w(),    t.scale.x(),       t.scale.y(),    t.scale.z()};
      std::copy(v, v + 10, chain_local_.begin() + j * 10);
      std::copy(chain_out_.model_positions[j].data(), chain_out_.model_positions[j].data() + 3,
                chain_model_.begin() + j * 3);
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
