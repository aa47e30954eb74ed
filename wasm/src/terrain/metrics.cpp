#include "metrics.h"

#include <algorithm>
#include <cmath>

namespace rigless {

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
      for (const auto& [s, e] : slow_stretches(track_speed(ta, a.fps, in.first, true), in.first, kSlowSpeed, kSlowLongerThan))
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
      const float shin = (shin_end(b) - b.position(f, leg.knee)).norm() / (shin_end(a) - a.position(f, leg.knee)).norm();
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
  return m;
}

}  // namespace rigless
