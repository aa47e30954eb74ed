// SkelAnimation prims as clips: the skeleton's bound animation first, then every other one whose
// joints the skeleton has; one frame per time code from the first sample to the last.
#include <algorithm>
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

namespace value = tinyusdz::value;
using tinyusdz::SkelAnimation;

template <typename T>
void sample_times(const tinyusdz::TypedAttribute<tinyusdz::Animatable<std::vector<T>>>& attr, std::set<double>& times) {
  const auto a = attr.get_value();
  if (!a || !a->is_timesamples()) return;
  for (const auto& s : a->get_timesamples().get_samples()) times.insert(s.t);
}

// The values of an array channel at time t (see sample_at); false when it is not authored.
template <typename T>
bool values_at(const tinyusdz::TypedAttribute<tinyusdz::Animatable<std::vector<T>>>& attr, double t,
               std::vector<T>& out) {
  const auto a = attr.get_value();
  if (!a) return false;
  return sample_at(*a, t, out);
}

std::string target_of(const nonstd::optional<tinyusdz::Relationship>& rel) {
  if (!rel) return "";
  if (rel->is_path()) return rel->targetPath.full_path_name();
  if (rel->is_pathvector() && !rel->targetPathVector.empty()) return rel->targetPathVector[0].full_path_name();
  return "";
}

struct ClipReader {
  const UsdStageWalk& walk;
  const UsdSkeletonBinding& binding;
  const std::vector<UsdBlendShapeTokens>& shapes;
  Asset& asset;

  Status read(const UsdPrim& at, const SkelAnimation& anim, Clip& clip);
  void move_roots(const Mat4d& skel_to_model_at_t, int frame, Clip& clip) const;
};

// The root joints of `frame`, placed through the skeleton's transform at the first time code,
// re-placed through its transform at the frame's: D = G(t) G0^-1, a turn, uniform scale and shift.
void ClipReader::move_roots(const Mat4d& g, int frame, Clip& clip) const {
  const Mat4d d = g * binding.skel_to_model.inverse();
  const Eigen::Matrix3d linear = d.block<3, 3>(0, 0);
  const double scale = std::cbrt(linear.determinant());
  const Eigen::Matrix3d turn = linear / scale;
  const Eigen::Quaterniond q(turn);
  const Eigen::Vector3d shift = d.block<3, 1>(0, 3);
  for (int j = 0; j < asset.skeleton.joint_count(); ++j) {
    if (asset.skeleton.parents[j] >= 0) continue;
    Transform& x = clip.at(frame, j);
    x.translation = (linear * x.translation.cast<double>() + shift).cast<float>();
    x.rotation = (q * x.rotation.cast<double>()).normalized().cast<float>();
    x.scale *= static_cast<float>(scale);
  }
}

Status ClipReader::read(const UsdPrim& at, const SkelAnimation& anim, Clip& clip) {
  const std::string where = "SkelAnimation " + at.path;
  const Skeleton& sk = asset.skeleton;
  const int J = sk.joint_count();
  std::vector<value::token> tokens;
  anim.joints.get_value(&tokens);
  std::vector<int> joint_of;
  int unknown = 0;
  for (const value::token& t : tokens) {
    auto found = binding.joint_of_token.find(t.str());
    joint_of.push_back(found == binding.joint_of_token.end() ? -1 : found->second);
    if (found == binding.joint_of_token.end()) ++unknown;
  }
  if (unknown)
    asset.notes.push_back(where + ": " + std::to_string(unknown) +
                          " joint(s) the skeleton does not have: their channels skipped");
  std::set<double> times;
  sample_times(anim.translations, times);
  sample_times(anim.rotations, times);
  sample_times(anim.scales, times);
  sample_times(anim.blendShapeWeights, times);
  // A skeleton whose prim (or an ancestor) moves: its motion is baked into the root joints, over
  // the union of both ranges.
  std::set<double> moves;
  xform_times(walk, binding.prim, moves);
  times.insert(moves.begin(), moves.end());
  const double step = walk.frame_step;
  const double first = times.empty() ? value::TimeCode::Default() : *times.begin();
  const double frames = times.empty() ? 1 : std::floor((*times.rbegin() - first) / step + 0.5) + 1;
  Status st = limits::check(where + ": frames", uint64_t(std::min(frames, 1e18)), limits::kFrames);
  if (st)
    st = limits::check(where + ": frames x joints", uint64_t(frames) * uint64_t(std::max(J, 1)),
                       limits::kClipTransforms);
  if (!st) return st;
  for (double t : times) {
    const double k = (t - first) / step;
    if (std::fabs(k - std::round(k)) > 1e-9) {
      asset.notes.push_back(where + ": time samples between frames: sampled at each frame");
      break;
    }
  }
  if (!moves.empty())
    asset.notes.push_back(where + ": the skeleton's prim transform is animated: baked into the root joint(s)");
  if (!times.empty() && first != 0)
    asset.notes.push_back(where + ": starts at time code " + format_time(first) + ", the clip's frame 0");

  clip.name = at.prim->element_name();
  clip.fps = static_cast<float>(walk.frames_per_second);
  std::vector<value::token> shape_tokens;
  anim.blendShapes.get_value(&shape_tokens);
  std::vector<std::vector<int>> shape_index;  // per entry of `shapes`, per target: index into the animation's weights
  for (const UsdBlendShapeTokens& s : shapes) {
    std::vector<int> index;
    bool any = false;
    for (const std::string& token : s.tokens) {
      int found = -1;
      for (size_t k = 0; k < shape_tokens.size(); ++k)
        if (shape_tokens[k].str() == token) found = int(k);
      index.push_back(found);
      any = any || found >= 0;
    }
    if (any) clip.morph_weights.push_back({s.mesh, int(s.tokens.size()), {}});
    shape_index.push_back(any ? index : std::vector<int>{});
  }
  clip.resize(static_cast<int>(frames), J);

  const Eigen::Matrix3d turn_m = binding.skel_to_model.block<3, 3>(0, 0) / binding.scale;
  const Eigen::Quaterniond turn(turn_m);
  const Eigen::Vector3d shift = binding.skel_to_model.block<3, 1>(0, 3);
  const float scale = static_cast<float>(binding.scale);
  std::vector<value::float3> translations;
  std::vector<value::quatf> rotations;
  std::vector<value::half3> scales;
  std::vector<float> weights;
  for (int f = 0; f < clip.frame_count; ++f) {
    const double t = times.empty() ? first : first + f * step;
    for (int j = 0; j < J; ++j) clip.at(f, j) = sk.rest_local[j];
    const bool has_t = values_at(anim.translations, t, translations);
    const bool has_r = values_at(anim.rotations, t, rotations);
    const bool has_s = values_at(anim.scales, t, scales);
    auto check = [&](bool has, size_t n, const char* what) {
      if (has && n != tokens.size())
        return Status::error("USD: " + where + ": " + what + " at time code " + format_time(t) + " has " +
                             std::to_string(n) + " values for " + std::to_string(tokens.size()) + " joints");
      return Status::success();
    };
    if (!(st = check(has_t, translations.size(), "translations")) ||
        !(st = check(has_r, rotations.size(), "rotations")) || !(st = check(has_s, scales.size(), "scales")))
      return st;
    for (size_t k = 0; k < tokens.size(); ++k) {
      const int j = joint_of[k];
      if (j < 0) continue;
      Transform x = clip.at(f, j);
      if (has_t) {
        x.translation = Vec3(translations[k][0], translations[k][1], translations[k][2]) * scale;
        if (sk.parents[j] < 0) x.translation = (turn_m * x.translation.cast<double>() + shift).cast<float>();
      }
      if (has_r) {
        const value::quatf& q = rotations[k];
        const Eigen::Quaterniond r = Eigen::Quaterniond(q.real, q.imag[0], q.imag[1], q.imag[2]).normalized();
        x.rotation = (sk.parents[j] < 0 ? turn * r : r).normalized().cast<float>();
      }
      if (has_s)
        x.scale = Vec3(value::half_to_float(scales[k][0]), value::half_to_float(scales[k][1]),
                       value::half_to_float(scales[k][2]));
      clip.at(f, j) = x;
    }
    if (!moves.empty()) move_roots(walk.to_model * world_at(walk, binding.prim, t), f, clip);
    if (!clip.morph_weights.empty() && values_at(anim.blendShapeWeights, t, weights)) {
      if (weights.size() != shape_tokens.size())
        return Status::error("USD: " + where + ": blendShapeWeights at time code " + format_time(t) + " has " +
                             std::to_string(weights.size()) + " values for " + std::to_string(shape_tokens.size()) +
                             " blend shapes");
      size_t w = 0;
      for (size_t s = 0; s < shapes.size(); ++s) {
        if (shape_index[s].empty()) continue;
        MorphWeights& mw = clip.morph_weights[w++];
        for (int k = 0; k < mw.target_count; ++k)
          if (shape_index[s][k] >= 0) mw.weights[size_t(f) * mw.target_count + k] = weights[shape_index[s][k]];
      }
    }
  }
  return Status::success();
}

}  // namespace

Status import_usd_clips(const tinyusdz::Stage& stage, const UsdStageWalk& walk, const UsdSkeletonBinding& binding,
                        const std::vector<UsdBlendShapeTokens>& shapes, Asset& asset) {
  if (binding.prim < 0) return Status::success();
  const UsdPrim& skel_at = walk.prims[binding.prim];
  std::string bound = target_of(skel_at.prim->as<tinyusdz::Skeleton>()->animationSource);
  if (bound.empty() && skel_at.skel_root >= 0)
    bound = target_of(walk.prims[skel_at.skel_root].prim->as<tinyusdz::SkelRoot>()->animationSource);
  std::vector<int> order;
  auto found = walk.by_path.find(bound);
  if (!bound.empty() && (found == walk.by_path.end() || !walk.prims[found->second].prim->as<SkelAnimation>()))
    asset.notes.push_back("skel:animationSource " + bound + " is not a SkelAnimation: skipped");
  else if (!bound.empty()) order.push_back(found->second);
  int foreign = 0;
  for (size_t i = 0; i < walk.prims.size(); ++i) {
    const SkelAnimation* anim = walk.prims[i].prim->as<SkelAnimation>();
    if (!anim || (!order.empty() && int(i) == order[0])) continue;
    std::vector<value::token> tokens;
    anim->joints.get_value(&tokens);
    bool ours = !tokens.empty() || !shapes.empty();
    for (const value::token& t : tokens) ours = ours && binding.joint_of_token.count(t.str());
    if (ours) order.push_back(int(i));
    else ++foreign;
  }
  if (foreign) asset.notes.push_back(std::to_string(foreign) + " SkelAnimation(s) for other joints skipped");
  ClipReader reader{walk, binding, shapes, asset};
  std::vector<Clip> clips;
  for (int i : order) {
    Clip clip;
    Status st = reader.read(walk.prims[i], *walk.prims[i].prim->as<SkelAnimation>(), clip);
    if (!st) return st;
    clips.push_back(std::move(clip));
  }
  asset.clips.insert(asset.clips.begin(), std::make_move_iterator(clips.begin()), std::make_move_iterator(clips.end()));
  return Status::success();
}

}  // namespace rigless
