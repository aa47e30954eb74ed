// glTF animations to clips: every TRS channel that targets a skeleton joint, and every "weights"
// channel of an imported mesh's node, is evaluated (LINEAR lerp/slerp, STEP, CUBICSPLINE Hermite)
// on one fixed frame grid per animation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "../core/limits.h"
#include "gltf_accessor.h"
#include "gltf_import_parts.h"

namespace rigless {

namespace {

enum class Path { translation, rotation, scale, weights };
enum class Interp { linear, step, cubic };

struct Channel {
  int joint = -1;  // or, for weights, the index into Asset::meshes:
  int mesh = -1;
  Path path = Path::translation;
  Interp interp = Interp::linear;
  const std::vector<double>* times = nullptr;
  const std::vector<double>* values = nullptr;  // #keys (x3 for cubic: in-tangent, value, out-tangent) by width
  int width = 3;  // 3, 4, or the mesh's morph target count
};

// Value of one channel at time t, as `width` doubles.
void evaluate(const Channel& c, double t, size_t& k, double* out) {
  const std::vector<double>& ts = *c.times;
  const std::vector<double>& v = *c.values;
  const int w = c.width;
  const size_t n = ts.size();
  const int stride = c.interp == Interp::cubic ? 3 : 1;  // elements per key
  const int mid = c.interp == Interp::cubic ? 1 : 0;     // the value within a key
  auto key = [&](size_t i, int part) { return &v[(i * stride + part) * w]; };
  if (t <= ts[0] || n == 1) {
    std::copy(key(0, mid), key(0, mid) + w, out);
    return;
  }
  if (t >= ts[n - 1]) {
    std::copy(key(n - 1, mid), key(n - 1, mid) + w, out);
    return;
  }
  while (k + 2 < n && ts[k + 1] <= t) ++k;  // frame times only grow
  // A frame on a key (float32 key times against the double frame grid) takes the key's value.
  const double tol = 1e-6 * std::max(1.0, std::abs(t));
  for (size_t i : {k, k + 1})
    if (std::abs(t - ts[i]) <= tol) {
      std::copy(key(i, mid), key(i, mid) + w, out);
      return;
    }
  const double dt = ts[k + 1] - ts[k];
  const double u = dt > 0 ? (t - ts[k]) / dt : 1.0;
  const double* a = key(k, mid);
  const double* b = key(k + 1, mid);
  if (c.interp == Interp::step) {
    std::copy(a, a + w, out);
  } else if (c.interp == Interp::cubic) {
    const double* out_tangent = key(k, 2);
    const double* in_tangent = key(k + 1, 0);
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    for (int i = 0; i < w; ++i) out[i] = h00 * a[i] + h10 * dt * out_tangent[i] + h01 * b[i] + h11 * dt * in_tangent[i];
  } else if (c.path == Path::rotation) {
    const Eigen::Quaterniond qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
    const Eigen::Quaterniond q = qa.normalized().slerp(u, qb.normalized());  // shortest path
    out[0] = q.x(), out[1] = q.y(), out[2] = q.z(), out[3] = q.w();
  } else {
    for (int i = 0; i < w; ++i) out[i] = a[i] + u * (b[i] - a[i]);
  }
}

// Frame rate for keys spanning [t0, t1]: the key spacing when every key lies on one grid (raised
// by an integer factor to at least 20 fps), else about 30 fps so the last key lands on a frame.
double frame_rate(const std::vector<Channel>& channels, double t0, double t1, std::string& how) {
  const double span = t1 - t0;
  double dt_min = INFINITY;
  for (const Channel& c : channels)
    for (size_t i = 1; i < c.times->size(); ++i) {
      const double d = (*c.times)[i] - (*c.times)[i - 1];
      if (d > 1e-6) dt_min = std::min(dt_min, d);
    }
  if (!std::isfinite(dt_min)) return 30.0;
  double rate = std::round(span / dt_min) / span;
  if (std::abs(rate - std::round(rate)) < 1e-3 * rate) rate = std::round(rate);  // float32 key times
  bool uniform = true;
  for (const Channel& c : channels)
    for (double t : *c.times) {
      const double f = (t - t0) * rate;
      if (std::abs(f - std::round(f)) > 0.01) uniform = false;
    }
  char text[96];
  if (uniform) {
    const double factor = rate < 20.0 ? std::ceil(30.0 / rate - 1e-9) : 1.0;
    if (factor > 1)
      std::snprintf(text, sizeof text, "keys every %.4g s, sampled %g times finer at %.4g fps", 1 / rate, factor,
                    rate * factor);
    else std::snprintf(text, sizeof text, "%.4g fps from its uniform keys", rate);
    how = text;
    return rate * factor;
  }
  rate = std::max(1.0, std::round(span * 30.0)) / span;
  std::snprintf(text, sizeof text, "keys are not uniform: resampled at %.4g fps", rate);
  how = text;
  return rate;
}

}  // namespace

Status import_gltf_clips(const tinygltf::Model& model, const GltfNodes& nodes, const std::vector<int>& mesh_of_node,
                         Asset& asset) {
  const Skeleton& sk = asset.skeleton;
  const int nj = sk.joint_count();
  int skipped_weights = 0, skipped_nodes = 0;
  std::string rates;
  for (size_t ai = 0; ai < model.animations.size(); ++ai) {
    const tinygltf::Animation& anim = model.animations[ai];
    const std::string where = "animation " + std::to_string(ai);
    std::map<int, std::vector<double>> data;  // accessor index -> values, shared between channels
    std::vector<Channel> channels;
    for (size_t ci = 0; ci < anim.channels.size(); ++ci) {
      const tinygltf::AnimationChannel& ch = anim.channels[ci];
      const std::string at = where + " channel " + std::to_string(ci);
      if (ch.target_node < 0 || ch.target_node >= static_cast<int>(model.nodes.size()))
        return Status::error(at + ": target node " + std::to_string(ch.target_node) + " does not exist");
      Channel c;
      if (ch.target_path == "weights") {
        c.path = Path::weights;
        c.mesh = mesh_of_node[ch.target_node];
        c.width = c.mesh < 0 ? 0 : static_cast<int>(asset.meshes[c.mesh].morph_targets.size());
        if (c.width == 0) {  // no imported mesh there, or it lost its targets
          ++skipped_weights;
          continue;
        }
      }
      c.joint = nodes.joint_of_node[ch.target_node];
      if (c.path != Path::weights && c.joint < 0) {
        ++skipped_nodes;
        continue;
      }
      if (ch.target_path == "translation") c.path = Path::translation;
      else if (ch.target_path == "rotation") c.path = Path::rotation, c.width = 4;
      else if (ch.target_path == "scale") c.path = Path::scale;
      else if (c.path != Path::weights) return Status::error(at + ": unknown target path '" + ch.target_path + "'");
      if (ch.sampler < 0 || ch.sampler >= static_cast<int>(anim.samplers.size()))
        return Status::error(at + ": sampler " + std::to_string(ch.sampler) + " does not exist");
      const tinygltf::AnimationSampler& sm = anim.samplers[ch.sampler];
      if (sm.interpolation == "STEP") c.interp = Interp::step;
      else if (sm.interpolation == "CUBICSPLINE") c.interp = Interp::cubic;
      else if (sm.interpolation.empty() || sm.interpolation == "LINEAR") c.interp = Interp::linear;
      else return Status::error(at + ": unknown interpolation '" + sm.interpolation + "'");
      for (int acc : {sm.input, sm.output})
        if (!data.count(acc)) {
          int comps = acc == sm.input || c.path == Path::weights ? 1 : c.width;
          Status s = read_accessor(model, acc, comps, data[acc]);
          if (!s) return Status::error(at + ": " + s.message);
        }
      c.times = &data[sm.input];
      c.values = &data[sm.output];
      const size_t keys = c.times->size();
      const size_t expect = keys * (c.interp == Interp::cubic ? 3 : 1) * c.width;
      if (keys == 0) return Status::error(at + ": accessor " + std::to_string(sm.input) + " has no key times");
      if (c.values->size() != expect)
        return Status::error(at + ": accessor " + std::to_string(sm.output) + " has " +
                             std::to_string(c.values->size() / c.width) + " values for " + std::to_string(keys) +
                             " keys");
      for (size_t i = 1; i < keys; ++i)
        if ((*c.times)[i] < (*c.times)[i - 1])
          return Status::error(at + ": accessor " + std::to_string(sm.input) + ": key time " + std::to_string(i) +
                               " is earlier than the one before");
      channels.push_back(c);
    }
    Clip clip;
    clip.name = anim.name.empty() ? "animation_" + std::to_string(ai) : anim.name;
    double t0 = INFINITY, t1 = -INFINITY;
    for (const Channel& c : channels) t0 = std::min(t0, c.times->front()), t1 = std::max(t1, c.times->back());
    int frames = 1;
    double rate = 30.0;
    std::string how = "no keyed joint channel";
    if (!channels.empty() && t1 > t0) {
      rate = frame_rate(channels, t0, t1, how);
      const double count = std::round((t1 - t0) * rate) + 1;
      if (count * nj > double(limits::kClipTransforms) || count > double(limits::kFrames))
        return Status::error(where + ": " + std::to_string(t1 - t0) + " s at " + std::to_string(rate) +
                             " fps is too long to sample (" + std::to_string(uint64_t(count)) + " frames x " +
                             std::to_string(nj) + " joints; the limits are " + std::to_string(limits::kFrames) +
                             " frames and " + std::to_string(limits::kClipTransforms) + " frames x joints)");
      frames = static_cast<int>(count);
    } else if (!channels.empty()) {
      how = "a single pose";
    }
    if (!channels.empty() && t0 > 1e-6) {
      char text[64];
      std::snprintf(text, sizeof text, ", starts at %.4g s (frame 0)", t0);
      how += text;
    }
    clip.fps = static_cast<float>(rate);
    clip.resize(frames, nj);
    for (int f = 0; f < frames; ++f)
      for (int j = 0; j < nj; ++j) clip.at(f, j) = sk.rest_local[j];  // unkeyed channels keep the rest value
    for (const Channel& c : channels) {
      size_t k = 0;
      std::vector<double> v(c.width);
      MorphWeights* w = nullptr;
      if (c.path == Path::weights) {
        for (MorphWeights& m : clip.morph_weights) w = m.mesh == c.mesh ? &m : w;
        if (!w) w = &clip.morph_weights.emplace_back();
        *w = {c.mesh, c.width, std::vector<float>(static_cast<size_t>(frames) * c.width)};
      }
      for (int f = 0; f < frames; ++f) {
        evaluate(c, t0 + f / rate, k, v.data());
        if (w) {
          for (int i = 0; i < c.width; ++i) w->weights[static_cast<size_t>(f) * c.width + i] = float(v[i]);
          continue;
        }
        Transform& t = clip.at(f, c.joint);
        if (c.path == Path::translation) t.translation = Vec3(float(v[0]), float(v[1]), float(v[2]));
        else if (c.path == Path::scale) t.scale = Vec3(float(v[0]), float(v[1]), float(v[2]));
        else {
          Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
          t.rotation = q.norm() > 1e-12 ? q.normalized().cast<float>() : Quat::Identity();
        }
      }
    }
    rates += (rates.empty() ? "" : "; ") + ("'" + clip.name + "' " + how);
    asset.clips.push_back(std::move(clip));
  }
  if (!rates.empty()) asset.notes.push_back("clip sampling: " + rates);
  if (skipped_weights)
    asset.notes.push_back(std::to_string(skipped_weights) +
                          " morph weight channel(s) skipped (no imported mesh with morph targets at their node)");
  if (skipped_nodes)
    asset.notes.push_back(std::to_string(skipped_nodes) +
                          " channel(s) animate nodes outside the skeleton and were skipped");
  return Status::success();
}

}  // namespace rigless
