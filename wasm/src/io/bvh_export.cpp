// BVH export: world transforms in double precision are re-expressed as unscaled local offsets and
// rotations, then as Z-X-Y Euler angles, so the written file reproduces the world joint positions
// even when the source had rest rotations or joint scale.
#include "bvh.h"

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>

namespace rigless {
namespace {

using Mat3d = Eigen::Matrix3d;
using Vec3d = Eigen::Vector3d;

// One joint of one pose, without scale: parent-relative offset and rotation.
struct UnscaledLocal {
  Vec3d offset;
  Mat3d rotation;
};

// The rotation part of a linear map: itself when orthonormal, else its polar factor U V^T.
Mat3d rotation_part(const Mat3d& m) {
  if ((m.transpose() * m - Mat3d::Identity()).cwiseAbs().maxCoeff() < 1e-9 && m.determinant() > 0) return m;
  Eigen::JacobiSVD<Mat3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3d u = svd.matrixU();
  if ((u * svd.matrixV().transpose()).determinant() < 0) u.col(2) = -u.col(2);  // mirrored scale
  return u * svd.matrixV().transpose();
}

// local: #J local TRS (parents first); out: #J unscaled parent-relative offsets and rotations that
// give the same world joint positions.
void unscaled_locals(const Skeleton& skeleton, const Transform* local, std::vector<UnscaledLocal>& out) {
  const int n = skeleton.joint_count();
  std::vector<Eigen::Matrix4d> world(n);
  std::vector<Mat3d> world_rotation(n);
  out.resize(n);
  for (int j = 0; j < n; ++j) {
    const Transform& t = local[j];
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<3, 3>(0, 0) =
        t.rotation.cast<double>().normalized().toRotationMatrix() * t.scale.cast<double>().asDiagonal();
    m.block<3, 1>(0, 3) = t.translation.cast<double>();
    const int p = skeleton.parents[j];
    world[j] = p < 0 ? m : Eigen::Matrix4d(world[p] * m);
    world_rotation[j] = rotation_part(world[j].block<3, 3>(0, 0));
    const Mat3d parent_rotation = p < 0 ? Mat3d::Identity() : world_rotation[p];
    const Vec3d parent_position = p < 0 ? Vec3d::Zero() : Vec3d(world[p].block<3, 1>(0, 3));
    out[j].offset = parent_rotation.transpose() * (world[j].block<3, 1>(0, 3) - parent_position);
    out[j].rotation = parent_rotation.transpose() * world_rotation[j];
  }
}

// Degrees (z, x, y) with R = Rz(z) * Rx(x) * Ry(y), x in [-90, 90].
Vec3d euler_zxy(const Mat3d& r) {
  const double x = std::atan2(r(2, 1), std::hypot(r(0, 1), r(1, 1)));
  double z, y;
  if (std::hypot(r(0, 1), r(1, 1)) > 1e-12) {
    z = std::atan2(-r(0, 1), r(1, 1));
    y = std::atan2(-r(2, 0), r(2, 2));
  } else {  // gimbal lock: only z + y (or z - y) is defined
    z = std::atan2(r(1, 0), r(0, 0));
    y = 0;
  }
  return Vec3d(z, x, y) * (180.0 / M_PI);
}

double unwrap(double angle, double previous) { return angle + 360.0 * std::round((previous - angle) / 360.0); }

// Of the two Euler triples of a rotation, the one nearest the previous frame's, with whole turns
// added, so curves stay continuous for editors that read the file.
Vec3d continuous_euler(const Vec3d& e, const Vec3d* previous) {
  if (!previous) return e;
  const Vec3d alt(e[0] + 180.0, 180.0 - e[1], e[2] + 180.0);
  Vec3d best = e;
  double best_distance = INFINITY;
  for (const Vec3d& c : {e, alt}) {
    Vec3d u(unwrap(c[0], (*previous)[0]), unwrap(c[1], (*previous)[1]), unwrap(c[2], (*previous)[2]));
    const double d = (u - *previous).cwiseAbs().sum();
    if (d < best_distance) best_distance = d, best = u;
  }
  return best;
}

void append_number(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v + 0.0);  // + 0.0 turns -0 into 0
  out += buf;
}

class BvhWriter {
 public:
  BvhWriter(const Skeleton& skeleton, const std::vector<UnscaledLocal>& rest,
            const std::vector<std::vector<UnscaledLocal>>& frames)
      : sk_(skeleton),
        rest_(rest),
        frames_(frames),
        children_(skeleton.joint_count()),
        animated_(skeleton.joint_count(), false) {
    for (int j = 0; j < sk_.joint_count(); ++j)
      if (sk_.parents[j] >= 0) children_[sk_.parents[j]].push_back(j);
    for (const std::vector<UnscaledLocal>& f : frames_)
      for (int j = 0; j < sk_.joint_count(); ++j)
        if ((f[j].offset - rest_[j].offset).cwiseAbs().maxCoeff() > 1e-7) animated_[j] = true;
  }

  // The HIERARCHY section; records the written joints, depth first, for the motion lines.
  void hierarchy(std::string& out) {
    out += "HIERARCHY\n";
    for (int j = 0; j < sk_.joint_count(); ++j)
      if (sk_.parents[j] < 0) joint(j, 0, out);
  }

  void motion(float fps, std::string& out) {
    out += "MOTION\nFrames: " + std::to_string(frames_.size()) + "\nFrame Time: ";
    append_number(out, 1.0 / fps);
    out += '\n';
    std::vector<Vec3d> previous(sk_.joint_count());
    for (size_t f = 0; f < frames_.size(); ++f) {
      bool first = true;
      for (const Written& w : order_) {
        const UnscaledLocal& l = frames_[f][w.joint];
        if (w.position) {
          const Vec3d d = l.offset - rest_[w.joint].offset;  // position channels add to the OFFSET
          for (int k = 0; k < 3; ++k) separate(out, first), append_number(out, d[k]);
        }
        const Vec3d e = continuous_euler(euler_zxy(l.rotation), f ? &previous[w.joint] : nullptr);
        previous[w.joint] = e;
        for (int k = 0; k < 3; ++k) separate(out, first), append_number(out, e[k]);
      }
      out += '\n';
    }
  }

 private:
  struct Written {
    int joint;
    bool position;
  };

  static void separate(std::string& out, bool& first) {
    if (!first) out += ' ';
    first = false;
  }

  bool end_site(int j) const {
    const int p = sk_.parents[j];
    return p >= 0 && children_[j].empty() && !animated_[j] && sk_.names[j] == sk_.names[p] + "_end";
  }

  void offset_line(int j, const std::string& indent, std::string& out) const {
    out += indent + "OFFSET";
    for (int k = 0; k < 3; ++k) out += ' ', append_number(out, rest_[j].offset[k]);
    out += '\n';
  }

  void joint(int j, int depth, std::string& out) {
    const std::string pad(depth, '\t'), in(depth + 1, '\t');
    if (end_site(j)) {
      out += pad + "End Site\n" + pad + "{\n";
      offset_line(j, in, out);
      out += pad + "}\n";
      return;
    }
    const bool position = sk_.parents[j] < 0 || animated_[j];
    out += pad + (sk_.parents[j] < 0 ? "ROOT " : "JOINT ") + sk_.names[j] + "\n" + pad + "{\n";
    offset_line(j, in, out);
    out += in + (position ? "CHANNELS 6 Xposition Yposition Zposition " : "CHANNELS 3 ") +
           "Zrotation Xrotation Yrotation\n";
    order_.push_back({j, position});
    for (int c : children_[j]) joint(c, depth + 1, out);
    out += pad + "}\n";
  }

  const Skeleton& sk_;
  const std::vector<UnscaledLocal>& rest_;
  const std::vector<std::vector<UnscaledLocal>>& frames_;
  std::vector<std::vector<int>> children_;
  std::vector<bool> animated_;  // translation differs from the rest offset on some frame
  std::vector<Written> order_;
};

}  // namespace

Status export_bvh(const Asset& asset, int clip_index, std::string& out_text) {
  const Skeleton& sk = asset.skeleton;
  if (sk.joint_count() == 0) return Status::error("nothing to write as BVH: the asset has no skeleton");
  Status st = sk.validate();
  if (!st) return st;
  for (const std::string& name : sk.names)
    if (name.empty() || name.find_first_of("\r\n") != std::string::npos || name.back() == '{')
      return Status::error("joint name '" + name + "' cannot be written in BVH");
  const bool rest_only = asset.clips.empty();
  if (!rest_only && (clip_index < 0 || clip_index >= static_cast<int>(asset.clips.size())))
    return Status::error("no clip " + std::to_string(clip_index) + " to write as BVH (the asset has " +
                         std::to_string(asset.clips.size()) + ")");
  if (!rest_only) {
    st = asset.clips[clip_index].validate(sk);
    if (!st) return st;
  }

  std::vector<UnscaledLocal> rest;
  unscaled_locals(sk, sk.rest_local.data(), rest);
  std::vector<std::vector<UnscaledLocal>> frames(rest_only ? 1 : asset.clips[clip_index].frame_count);
  for (size_t f = 0; f < frames.size(); ++f)
    unscaled_locals(sk, rest_only ? sk.rest_local.data() : &asset.clips[clip_index].at(static_cast<int>(f), 0),
                    frames[f]);

  auto finite = [](const std::vector<UnscaledLocal>& pose) {
    for (const UnscaledLocal& l : pose)
      if (!l.offset.allFinite() || !l.rotation.allFinite()) return false;
    return true;
  };
  bool ok = finite(rest);
  for (const std::vector<UnscaledLocal>& f : frames) ok = ok && finite(f);
  if (!ok) return Status::error("cannot write BVH: a joint transform is not finite");

  BvhWriter writer(sk, rest, frames);
  out_text.clear();
  writer.hierarchy(out_text);
  writer.motion(rest_only ? 30.0f : asset.clips[clip_index].fps, out_text);
  return Status::success();
}

}  // namespace rigless
