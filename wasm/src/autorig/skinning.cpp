#include "skinning.h"

#include "../core/fk.h"

namespace rigless::autorig {

void skin_matrices(const Skeleton& skeleton, const std::vector<Transform>& local, std::vector<Mat4>& skin) {
  std::vector<Mat4> rest, posed;
  local_to_model(skeleton, skeleton.rest_local, rest);
  local_to_model(skeleton, local, posed);
  skin.resize(rest.size());
  for (size_t j = 0; j < rest.size(); ++j) skin[j] = posed[j] * rest[j].inverse();
}

void skin_mesh(const std::vector<Vec3>& rest, const SkinWeights& weights, const std::vector<Mat4>& skin,
               SkinMethod method, std::vector<Vec3>& out) {
  out.resize(rest.size());
  if (method == SkinMethod::linear) {
    for (size_t i = 0; i < rest.size(); ++i) {
      Eigen::Vector4f p = Eigen::Vector4f::Zero();
      for (int k = 0; k < 4; ++k)
        if (weights.weights[i][k] > 0)
          p += weights.weights[i][k] * (skin[weights.joints[i][k]] * rest[i].homogeneous());
      out[i] = p.head<3>();
    }
    return;
  }
  // Dual quaternions (real q, dual d = 0.5 * t * q) per joint.
  const size_t J = skin.size();
  std::vector<Quat> real(J), dual(J);
  for (size_t j = 0; j < J; ++j) {
    Eigen::Matrix3f m = skin[j].block<3, 3>(0, 0);
    const Eigen::JacobiSVD<Eigen::Matrix3f> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
    m = svd.matrixU() * svd.matrixV().transpose();  // rotation part, scale dropped
    real[j] = Quat(m).normalized();
    const Vec3 t = skin[j].block<3, 1>(0, 3);
    dual[j].coeffs() = (Quat(0, t.x(), t.y(), t.z()) * real[j]).coeffs() * 0.5f;
  }
  for (size_t i = 0; i < rest.size(); ++i) {
    Eigen::Vector4f br = Eigen::Vector4f::Zero(), bd = Eigen::Vector4f::Zero();
    const Quat& pivot = real[weights.joints[i][0]];
    for (int k = 0; k < 4; ++k) {
      const float w = weights.weights[i][k];
      if (w <= 0) continue;
      const int j = weights.joints[i][k];
      const float sign = real[j].coeffs().dot(pivot.coeffs()) < 0 ? -1.0f : 1.0f;  // shortest path
      br += sign * w * real[j].coeffs();
      bd += sign * w * dual[j].coeffs();
    }
    const float norm = br.norm();
    if (norm < 1e-8f) {
      out[i] = rest[i];
      continue;
    }
    Quat qr, qd;
    qr.coeffs() = br / norm;
    qd.coeffs() = bd / norm;
    const Quat tq = qd * qr.conjugate();  // t = 2 * d * conj(r)
    out[i] = qr * rest[i] + 2.0f * Vec3(tq.x(), tq.y(), tq.z());
  }
}

}  // namespace rigless::autorig
