#include "metrics.h"

#include <algorithm>
#include <cmath>

namespace rigless {
namespace {

float quantile(std::vector<float> v, float q) {
  if (v.empty()) return 0.0f;
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * v.size()));
  std::nth_element(v.begin(), v.begin() + i, v.end());
  return v[i];
}

float knee_flexion_degrees(const ClipMotion& c, int f, const Leg& leg) {
  const Vec3 thigh = c.position(f, leg.knee) - c.position(f, leg.upper),
             shin = c.position(f, leg.ankle) - c.position(f, leg.knee);
  const float cosine = thigh.dot(shin) / std::max(1e-12f, thigh.norm() * shin.norm());
  return std::acos(std::clamp(cosine, -1.0f, 1.0f)) * 57.2957795f;
}

// The crouch figures and knee flexions of TerrainMetrics.
void posture_metrics(const MetricsInput& in, TerrainMetrics& m) {
  const ClipMotion& a = *in.input;
  const ClipMotion& b = *in.output;
  const int hip = in.feet->hip;
  std::vector<float> crouch, flex_in, flex_out;
  for (int f = in.first; f < a.frames; ++f) {
    const float root = f < static_cast<int>(in.root_offset.size()) ? in.root_offset[f] : 0.0f;
    float reference = a.position(f, hip).y() + root;
    for (const Leg& leg : in.feet->legs) {
      const float d = (a.position(f, leg.upper) - a.position(f, leg.ankle)).norm();
      const Vec3 s = b.position(f, leg.upper), k = b.position(f, leg.ankle);
      const float across2 = (s.x() - k.x()) * (s.x() - k.x()) + (s.z() - k.z()) * (s.z() - k.z());
      const float socket_y = k.y() + std::sqrt(std::max(0.0f, d * d - across2));
      reference = std::min(reference, b.position(f, hip).y() + socket_y - s.y());
      flex_in.push_back(knee_flexion_degrees(a, f, leg));
      flex_out.push_back(knee_flexion_degrees(b, f, leg));
    }
    crouch.push_back(std::max(0.0f, reference - b.position(f, hip).y()));
  }
  m.crouch_median = quantile(crouch, 0.5f);
  m.crouch_p95 = quantile(crouch, 0.95f);
  m.knee_flexion_input_median = quantile(flex_in, 0.5f);
  m.knee_flexion_output_median = quantile(flex_out, 0.5f);
  m.knee_flexion_input_max = flex_in.empty() ? 0.0f : *std::max_element(flex_in.begin(), flex_in.end());
  m.knee_flexion_output_max = flex_out.empty() ? 0.0f : *std::max_element(flex_out.begin(), flex_out.end());
}

}  // namespace

TerrainMetrics terrain_metrics(const MetricsInput& in) {
  TerrainMetrics m;
  const ClipMotion& a = *in.input;
  const ClipMotion& b = *in.output;
  const int n = a.frames;
  int k = 0;
  for (const Leg& leg : in.feet->legs)
    for (const FootPoint& pt : leg.points) {
      const std::vector<Vec3> ta = point_track(a, pt), tb = point_track(b, pt);
      const float c = in.clearance[k];
      float ground_y = 0.0f;
      for (int f = in.first; f < n; ++f) {
        const GroundHit h = project_to_ground(*in.ground, tb[f], in.project);
        ground_y = h.hit ? h.point.y() : in.floor.height(tb[f]);
        const float h_out = tb[f].y() - ground_y, h_in = ta[f].y() - in.floor.height(ta[f]);
        m.max_sink = std::max(m.max_sink, std::max(0.0f, c - h_out) - std::max(0.0f, c - h_in));
        if (in.down[k][f]) m.max_contact_error = std::max(m.max_contact_error, std::fabs(h_out - c));
      }
      for (const auto& [s, e] :
           slow_stretches(track_speed(ta, a.fps, in.first, true), in.first, kSlowSpeed, kSlowLongerThan))
        for (int g = s; g <= e; ++g) {
          const Vec3 d = tb[g] - tb[s];
          m.max_drift = std::max(m.max_drift, std::hypot(d.x(), d.z()));
        }
      ++k;
    }
  const int hip = in.feet->hip;
  for (int f = in.first + 1; f + 1 < n; ++f) {
    auto accel = [&](const ClipMotion& c) {
      return std::fabs(c.position(f + 1, hip).y() - 2 * c.position(f, hip).y() + c.position(f - 1, hip).y());
    };
    m.root_accel_input = std::max(m.root_accel_input, accel(a));
    m.root_accel_output = std::max(m.root_accel_output, accel(b));
  }
  for (const Leg& leg : in.feet->legs)
    for (int f = in.first; f < n; ++f) {
      // The lower leg ends at the ankle, or for a detached foot at the shin's own end.
      auto shin_end = [&](const ClipMotion& c) {
        return leg.detached ? Vec3((c.at(f, leg.knee) * leg.shin_end_local.homogeneous()).head<3>())
                            : c.position(f, leg.ankle);
      };
      const float thigh = (b.position(f, leg.knee) - b.position(f, leg.upper)).norm() /
                          (a.position(f, leg.knee) - a.position(f, leg.upper)).norm();
      const float shin =
          (shin_end(b) - b.position(f, leg.knee)).norm() / (shin_end(a) - a.position(f, leg.knee)).norm();
      for (float s : {thigh, shin}) {
        m.bone_scale_min = std::min(m.bone_scale_min, s);
        m.bone_scale_max = std::max(m.bone_scale_max, s);
      }
      auto bend = [&](const ClipMotion& c) {
        return Vec3((c.position(f, leg.knee) - c.position(f, leg.upper))
                        .cross(c.position(f, leg.ankle) - c.position(f, leg.knee)));
      };
      const Vec3 ba = bend(a), bb = bend(b);
      const float scale = leg.length * leg.length * 1e-2f;  // skip nearly straight legs: no defined bend
      if (ba.norm() > scale && bb.norm() > scale)
        m.min_knee_agreement = std::min(m.min_knee_agreement, ba.normalized().dot(bb.normalized()));
    }
  posture_metrics(in, m);
  return m;
}

}  // namespace rigless
