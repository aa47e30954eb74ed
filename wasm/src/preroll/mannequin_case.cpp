#include "mannequin_case.h"

#include <cmath>

#include "../autorig/skinning.h"
#include "../samples/samples.h"

namespace rigless::preroll {

Status mannequin_arm_raise(double degrees, Vertices& V, Faces& F, Vertices& target) {
  Asset asset;
  if (Status s = make_sample("mannequin", asset); !s) return s;
  if (asset.meshes.empty() || !asset.meshes[0].skinned()) return Status::error("mannequin sample: no skinned mesh");
  const Mesh& mesh = asset.meshes[0];
  const int shoulder = asset.skeleton.find("LeftArm");
  if (shoulder < 0) return Status::error("mannequin sample: no joint LeftArm");

  // The rest pose has identity rotations, so a local turn at the shoulder is that turn in model space.
  std::vector<Transform> pose = asset.skeleton.rest_local;
  pose[shoulder].rotation =
      Quat(Eigen::AngleAxisf(static_cast<float>(degrees * M_PI / 180.0), Vec3::UnitZ())) * pose[shoulder].rotation;
  std::vector<Mat4> skin;
  autorig::skin_matrices(asset.skeleton, pose, skin);
  const autorig::SkinWeights weights{mesh.skin_joints, mesh.skin_weights};
  std::vector<Vec3> posed;
  autorig::skin_mesh(mesh.positions, weights, skin, autorig::SkinMethod::dual_quaternion, posed);

  const Eigen::Index nv = mesh.vertex_count();
  V.resize(nv, 3);
  target.resize(nv, 3);
  for (Eigen::Index v = 0; v < nv; ++v) {
    V.row(v) = mesh.positions[v].cast<double>().transpose();
    target.row(v) = posed[v].cast<double>().transpose();
  }
  F.resize(mesh.triangle_count(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) F(f, k) = static_cast<int>(mesh.triangles[f][k]);
  return Status::success();
}

}  // namespace rigless::preroll
