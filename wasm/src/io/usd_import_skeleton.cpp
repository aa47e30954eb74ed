// The stage's first Skeleton as the asset's skeleton: joint paths to parents, names, rest pose,
// and the map from skeleton space into the asset's model space (metres, +Y up).
#include <cmath>
#include <set>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <stage.hh>
#include <usdSkel.hh>
#pragma GCC diagnostic pop

#include "../core/limits.h"
#include "usd_import_parts.h"

namespace rigless {

namespace {

// A joint transform (skeleton units) as TRS; its shear, if any, is lost (said by the caller).
Transform trs_of(const Mat4d& m, bool& sheared) {
  Eigen::Matrix3d linear = m.block<3, 3>(0, 0);
  Eigen::Vector3d scale(linear.col(0).norm(), linear.col(1).norm(), linear.col(2).norm());
  if (linear.determinant() < 0) scale.x() = -scale.x();
  Eigen::Matrix3d rotation = linear;
  for (int c = 0; c < 3; ++c) rotation.col(c) /= scale(c) != 0 ? scale(c) : 1;
  if ((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-5) sheared = true;
  Transform t;
  t.translation = m.block<3, 1>(0, 3).cast<float>();
  t.rotation = Eigen::Quaterniond(rotation).normalized().cast<float>();
  t.scale = scale.cast<float>();
  return t;
}

}  // namespace

Status import_usd_skeleton(const tinyusdz::Stage& stage, const UsdStageWalk& walk, UsdSkeletonBinding& binding,
                           Asset& asset) {
  std::string others;  // the Skeletons after the first: an asset has one skeleton
  int skipped = 0;
  for (size_t i = 0; i < walk.prims.size(); ++i)
    if (walk.prims[i].prim->as<tinyusdz::Skeleton>()) {
      if (binding.prim < 0) {
        binding.prim = static_cast<int>(i);
      } else if (++skipped <= 8) {
        others += (others.empty() ? "" : ", ") + walk.prims[i].path;
      }
    }
  if (skipped)
    asset.notes.push_back(std::to_string(skipped) + " more Skeleton(s) not imported (" + others +
                          (skipped > 8 ? ", …" : "") + "): the first, " + walk.prims[binding.prim].path +
                          ", is the asset's skeleton");
  if (binding.prim < 0) return Status::success();
  const UsdPrim& at = walk.prims[binding.prim];
  const tinyusdz::Skeleton& skel = *at.prim->as<tinyusdz::Skeleton>();
  const std::string where = "Skeleton " + at.path;

  std::vector<tinyusdz::value::token> joints;
  skel.joints.get_value(&joints);  // none: a skeleton that only drives blend shapes
  Status st = limits::check(where + ": joints", joints.size(), limits::kJoints);
  if (!st) return st;
  const size_t J = joints.size();

  // Skeleton space -> model space: the prim's world transform, then the stage's units and axes.
  const Mat4d g = walk.to_model * at.world;
  const Eigen::Matrix3d linear = g.block<3, 3>(0, 0);
  const double det = linear.determinant();
  if (!(det > 0) || !std::isfinite(det))
    return Status::error("USD: " + where + ": its transform is singular or mirrored");
  binding.scale = std::cbrt(det);
  const Eigen::Matrix3d rotation = linear / binding.scale;
  if ((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-5)
    return Status::error("USD: " + where + ": its transform scales unevenly or shears (not a joint frame)");
  binding.skel_to_model = g;

  Skeleton& sk = asset.skeleton;
  std::vector<tinyusdz::value::token> names;
  const bool has_names = skel.jointNames.get_value(&names) && names.size() == J;
  std::set<std::string> taken;
  int renamed = 0;
  for (size_t j = 0; j < J; ++j) {
    const std::string token = joints[j].str();
    if (token.empty()) return Status::error("USD: " + where + ": joint " + std::to_string(j) + " has an empty path");
    if (binding.joint_of_token.count(token))
      return Status::error("USD: " + where + ": joint path '" + token + "' appears twice");
    const size_t slash = token.find_last_of('/');
    int parent = -1;
    if (slash != std::string::npos) {
      auto found = binding.joint_of_token.find(token.substr(0, slash));
      if (found == binding.joint_of_token.end())
        return Status::error("USD: " + where + ": joint '" + token + "' comes before its parent (or has none)");
      parent = found->second;
    }
    std::string name = has_names && !names[j].str().empty() ? names[j].str() : token.substr(slash + 1);
    if (taken.count(name)) name += "_" + std::to_string(j), ++renamed;
    while (taken.count(name)) name += "_";
    taken.insert(name);
    binding.joint_of_token[token] = static_cast<int>(j);
    binding.joint_tokens.push_back(token);
    sk.names.push_back(name);
    sk.parents.push_back(parent);
  }
  if (renamed) asset.notes.push_back(std::to_string(renamed) + " duplicate joint name(s) got a _<index> suffix");

  // Rest (local, skeleton units) and bind (skeleton space) transforms.
  std::vector<tinyusdz::value::matrix4d> rest_usd, bind_usd;
  const bool has_rest = skel.restTransforms.get_value(&rest_usd) && rest_usd.size() == J;
  const bool has_bind = skel.bindTransforms.get_value(&bind_usd) && bind_usd.size() == J;
  std::vector<Mat4d> bind(J, Mat4d::Identity()), rest(J, Mat4d::Identity());
  for (size_t j = 0; j < J; ++j) {
    if (has_bind) bind[j] = usd_matrix(bind_usd[j].m);
    if (has_rest) rest[j] = usd_matrix(rest_usd[j].m);
  }
  if (!has_rest && has_bind) {
    for (size_t j = 0; j < J; ++j) rest[j] = sk.parents[j] < 0 ? bind[j] : bind[sk.parents[j]].inverse() * bind[j];
    asset.notes.push_back(where + " has no restTransforms: the rest pose is its bind pose");
  }
  if (!has_bind) {
    for (size_t j = 0; j < J; ++j) bind[j] = sk.parents[j] < 0 ? rest[j] : bind[sk.parents[j]] * rest[j];
    if (has_rest) asset.notes.push_back(where + " has no bindTransforms: the bind pose is its rest pose");
  }
  if (!has_rest && !has_bind)
    asset.notes.push_back(where + " has neither rest nor bind transforms: identity rest pose");

  // Into model space: every translation scaled, roots turned and placed by G; joint frames keep unit scale.
  bool sheared = false;
  const Eigen::Quaterniond turn(rotation);
  const Eigen::Vector3d shift = g.block<3, 1>(0, 3);
  for (size_t j = 0; j < J; ++j) {
    Transform t = trs_of(rest[j], sheared);
    t.translation *= static_cast<float>(binding.scale);
    if (sk.parents[j] < 0) {
      t.translation = (rotation * t.translation.cast<double>() + shift).cast<float>();
      t.rotation = (turn * t.rotation.cast<double>()).normalized().cast<float>();
    }
    sk.rest_local.push_back(t);
    Mat4d b = g * bind[j];
    b.block<3, 3>(0, 0) /= binding.scale;
    binding.bind_model.push_back(b);
  }
  if (sheared) asset.notes.push_back(where + ": sheared rest transform(s) kept as translation, rotation and scale");
  return Status::success();
}

}  // namespace rigless
