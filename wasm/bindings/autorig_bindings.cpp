// Auto-rig: Skeleton Rest / Pose from a mesh with no rig, the pose tools (interpolate, sample
// keys, fix), bone-heat weights and skinning, and the skinned GLB export.
#include <emscripten/bind.h>

#include <cmath>
#include <string>
#include <vector>

#include "../src/autorig/bone_heat.h"
#include "../src/autorig/pose_tools.h"
#include "../src/autorig/skeleton_pose.h"
#include "../src/autorig/skeleton_rest.h"
#include "../src/autorig/skinning.h"
#include "../src/core/fk.h"
#include "../src/io/gltf.h"
#include "marshal.h"

using namespace rigless;
using namespace rigless::bindings;

namespace {

namespace ar = rigless::autorig;

// A rig built from one rest mesh; every later call (pose, weights, deform, export) uses it.
class AutoRigHandle {
 public:
  // positions  #V*3 model space; indices  #F*3.
  val build(const val& positions, const val& indices) {
    rest_ = vec3s_from(positions);
    triangles_ = triangles_from(indices);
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
    val parents = val::array();
    for (int j = 0; j < rig_.skeleton.joint_count(); ++j) parents.call<void>("push", rig_.skeleton.parents[j]);
    out.set("names", strings_js(rig_.skeleton.names));
    out.set("parents", parents);
    out.set("positions", vec3s_js(rig_.joints_model));
    out.set("tips", vec3s_js(rig_.tips_model));
    out.set("restLocal", transforms_js(rig_.skeleton.rest_local));
    out.set("up", vec3s_js({rig_.frame.up}));
    out.set("facing", vec3s_js({rig_.frame.facing}));
    out.set("left", vec3s_js({rig_.frame.left}));
    out.set("height", rig_.frame.height);
    out.set("notes", strings_js(rig_.notes));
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
      o.set("faces", typed_array("Uint32Array", r.ring.faces.data(), r.ring.faces.size()));
      ar::ring_points(r.ring, rig_.body.positions, pts);
      o.set("points", vec3s_js(pts));
      out.call<void>("push", o);
    }
    return out;
  }

  // Skeleton Pose from a posed mesh of the rest mesh's topology: { ok, local #J*10, positions #J*3 }.
  val pose(const val& positions) const {
    if (!built_) return error_value("no rest skeleton yet (build first)");
    ar::SkeletonPoseJob job;
    job.rig = &rig_;
    job.positions = vec3s_from(positions);
    ar::PosedSkeleton posed;
    const Status s = job.run(posed);
    if (!s) return error_value(s.message);
    val out = ok_value();
    out.set("local", transforms_js(posed.local));
    out.set("positions", vec3s_js(posed.joints_model));
    return out;
  }

  // Bone-heat weights: { ok, joints Uint16Array #V*4, weights Float32Array #V*4 }.
  val weights() {
    const Status s = ensure_weights();
    if (!s) return error_value(s.message);
    val out = ok_value();
    out.set("joints", typed_array("Uint16Array", weights_.joints[0].data(), weights_.joints.size() * 4));
    out.set("weights", typed_array("Float32Array", weights_.weights[0].data(), weights_.weights.size() * 4));
    return out;
  }

  // Mesh Deform of one pose (#J*10 local) by "linear" or "dq" skinning: { ok, positions #V*3 }.
  val deform(const val& local, const std::string& method) {
    std::vector<Transform> pose;
    if (!finite_transforms_from(floats_from(local), 0, rig_.skeleton.joint_count(), pose))
      return error_value("a pose needs " + std::to_string(rig_.skeleton.joint_count()) + " x 10 finite numbers");
    if (method != "linear" && method != "dq")
      return error_value("unknown skinning method '" + method + "' (linear or dq)");
    const Status s = ensure_weights();
    if (!s) return error_value(s.message);
    std::vector<Mat4> skin;
    std::vector<Vec3> out_positions;
    ar::skin_matrices(rig_.skeleton, pose, skin);
    ar::skin_mesh(rest_, weights_, skin, method == "dq" ? ar::SkinMethod::dual_quaternion : ar::SkinMethod::linear,
                  out_positions);
    val out = ok_value();
    out.set("positions", vec3s_js(out_positions));
    return out;
  }

  // Pose Interpolate: #count*J*10 local poses from a to b (the key frames are evenly spaced).
  val interpolate(const val& a, const val& b, int count) const {
    const int J = rig_.skeleton.joint_count();
    std::vector<Transform> pa, pb;
    if (!finite_transforms_from(floats_from(a), 0, J, pa) || !finite_transforms_from(floats_from(b), 0, J, pb))
      return error_value("a pose needs " + std::to_string(J) + " x 10 finite numbers");
    std::vector<ar::KeyPose> keys;
    ar::pose_interpolate(pa, pb, count, 1.0f, keys);
    std::vector<float> f;
    for (const ar::KeyPose& k : keys)
      for (const Transform& t : k.local) push_transform(f, t);
    val out = ok_value();
    out.set("poses", floats_js(f));
    return out;
  }

  // The pose at `frame` between key poses (#K frames ascending, #K*J*10 local poses).
  val sampleKeys(const val& frames, const val& poses, float frame) const {
    const int J = rig_.skeleton.joint_count();
    const std::vector<float> fr = floats_from(frames);
    const std::vector<float> ps = floats_from(poses);
    std::vector<ar::KeyPose> keys(fr.size());
    for (size_t k = 0; k < keys.size(); ++k) {
      keys[k].frame = fr[k];
      if (!finite_transforms_from(ps, k * J * 10, J, keys[k].local) || (k && !(fr[k] >= fr[k - 1])))
        return error_value("key pose " + std::to_string(k) + " is malformed or out of frame order");
    }
    std::vector<Transform> out_pose;
    ar::sample_key_poses(keys, frame, out_pose);
    val out = ok_value();
    out.set("local", transforms_js(out_pose));
    return out;
  }

  // Pose Fix: turns `joint` of a pose by the quaternion (x, y, z, w) in its own frame.
  val fix(const val& local, const std::string& joint, float x, float y, float z, float w) const {
    std::vector<Transform> pose;
    if (!finite_transforms_from(floats_from(local), 0, rig_.skeleton.joint_count(), pose))
      return error_value("a pose needs " + std::to_string(rig_.skeleton.joint_count()) + " x 10 finite numbers");
    const int j = rig_.skeleton.find(joint);
    if (j < 0) return error_value("no joint named '" + joint + "'");
    const Quat q = Quat(w, x, y, z);
    if (!q.coeffs().allFinite() || q.norm() < 1e-6f) return error_value("the rotation is not a quaternion");
    ar::pose_fix(pose, j, q.normalized());
    val out = ok_value();
    out.set("local", transforms_js(pose));
    return out;
  }

  // GLB of the rest mesh skinned to the skeleton, with the #F*J*10 frames (may be empty) as a clip.
  val exportGlb(const val& frames, float fps, const std::string& clip_name) {
    const Status s = ensure_weights();
    if (!s) return error_value(s.message);
    const int J = rig_.skeleton.joint_count();
    const std::vector<float> f = floats_from(frames);
    if (f.size() % (J * 10))
      return error_value("frames must hold whole poses of " + std::to_string(J) + " x 10 numbers");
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
        if (!finite_transforms_from(f, static_cast<size_t>(k) * J * 10, J, pose))
          return error_value("frame " + std::to_string(k) + " has a non-finite value");
        for (int j = 0; j < J; ++j) clip.at(k, j) = pose[j];
      }
      asset.clips.push_back(std::move(clip));
    }
    Status v = asset.validate();
    std::vector<uint8_t> bytes;
    if (v) v = export_glb(asset, -1, bytes);
    if (!v) return error_value(v.message);
    val out = ok_value();
    out.set("bytes", bytes_js(bytes));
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
val autorigSkin(const val& positions, const val& joints, const val& weights, const val& skin,
                const std::string& method) {
  const std::vector<Vec3> rest = vec3s_from(positions);
  const std::vector<uint16_t> js = numbers_from<uint16_t>(joints);
  const std::vector<float> ws = floats_from(weights);
  const std::vector<float> ms = floats_from(skin);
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
      if (w.weights[i][k] != 0 && w.joints[i][k] >= nj)
        return error_value("vertex " + std::to_string(i) + " uses a missing joint");
    }
  std::vector<Mat4> m(nj);
  for (size_t j = 0; j < nj; ++j) m[j] = Eigen::Map<const Mat4>(ms.data() + 16 * j);
  std::vector<Vec3> out_positions;
  ar::skin_mesh(rest, w, m, method == "dq" ? ar::SkinMethod::dual_quaternion : ar::SkinMethod::linear, out_positions);
  val out = ok_value();
  out.set("positions", vec3s_js(out_positions));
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
