#include "step_clear.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "blend_math.h"

namespace rigless {

// A foot put down across a step edge (a point held over a higher or lower tread than the
// others) is moved along its own length, by the least of up to 30 cm, until every point that
// is down stands on one level, 3 cm clear of an edge, and no point that is up would be below
// the ground there; zero when it already does or no move helps. Down points are sampled at
// the start, middle and end of each lock, up points every 4 frames of the phase and on the
// frames just before and after it (a toe that sweeps forward as it lifts off must not go into
// the riser ahead), each with a margin around it.
Vec3 step_clear_shift(const LegMotion& leg, const std::vector<Lock>& locks, int first, int last, const Quat& slope,
                      const Vec3& carry, const Ground& ground, const CaptureFloor& floor,
                      const ProjectOptions& project) {
  const int P = static_cast<int>(leg.point_offset.size());
  if (P < 2) return Vec3::Zero();
  auto at = [&](int k, int f) {
    return Vec3(leg.ankle_position[f] + carry + (slope * leg.ankle_rotation[f]).normalized() * leg.point_offset[k][f]);
  };
  std::vector<Vec3> down;
  struct Up {
    Vec3 p;
    float above;  // how far the input holds it over its own clearance
  };
  std::vector<Up> up;
  for (const Lock& l : locks)
    for (int f : {l.first, (l.first + l.last) / 2, l.last}) down.push_back(at(l.point, f));
  const int n = static_cast<int>(leg.ankle_position.size());
  auto add_up = [&](int f) {
    for (int k = 0; k < P; ++k)
      if (!leg.down[k][f]) up.push_back({at(k, f), leg.input_height[k][f] - leg.clearance[k]});
  };
  if (first > 0) add_up(first - 1);
  for (int f = first; f <= last; f += 4) add_up(f);
  if (last + 1 < n) add_up(last + 1);
  Vec3 along = at(P - 1, first) - at(0, first);
  along.y() = 0.0f;
  if (along.norm() < 1e-3f) return Vec3::Zero();
  along.normalize();
  // Each down point is tested a margin to either side along and across the foot as well, so
  // that a foot moved off an edge clears it (a point just over the edge flips between the
  // levels), also an edge the foot crosses at a slant.
  const float margin = 0.015f;
  const Vec3 side = along.cross(Vec3::UnitY());
  const Vec3 around[] = {Vec3::Zero(), along * margin, -along * margin, side * margin, -side * margin};
  // Levels are told apart from the plane that best fits the ground under the down points, so a
  // smooth slope or bump is one level: measured as the plain spread of heights, a foot on the
  // bumps' flanks (5 cm over 1 m) was moved up to 30 cm to a crest or trough, and its swing then
  // made that up at 6 cm per frame (CMU 02_01).
  auto fits = [&](const Vec3& shift, float& spread) {
    const Vec3 o = down[0] + shift;  // the plane's origin
    std::vector<Vec3> samples;
    samples.reserve(down.size() * 5);
    Eigen::Matrix3f A = Eigen::Matrix3f::Zero();
    Eigen::Vector3f b = Eigen::Vector3f::Zero();
    for (const Vec3& x : down)
      for (const Vec3& m : around) {
        const Vec3 y = x + shift + m;
        const Vec3 s(y.x(), ground_y(ground, y, project, floor.height(y)), y.z());
        const Eigen::Vector3f row(1.0f, s.x() - o.x(), s.z() - o.z());
        A += row * row.transpose();
        b += row * s.y();
        samples.push_back(s);
      }
    A(1, 1) += 1e-6f, A(2, 2) += 1e-6f;
    Eigen::Vector3f plane = A.ldlt().solve(b);
    if (!plane.allFinite()) plane = Eigen::Vector3f(samples[0].y(), 0.0f, 0.0f);
    auto level = [&](const Vec3& y) { return plane[0] + plane[1] * (y.x() - o.x()) + plane[2] * (y.z() - o.z()); };
    float lo = 1e30f, hi = -1e30f;
    for (const Vec3& s : samples) lo = std::min(lo, s.y() - level(s)), hi = std::max(hi, s.y() - level(s));
    spread = hi - lo;
    if (spread >= 0.02f) return false;
    for (const Up& u : up)
      for (const Vec3& m : around) {  // the margin too: a toe sweeping past a riser's top edge
        const Vec3 y = u.p + shift + m;
        if (ground_y(ground, y, project, floor.height(y)) > level(y) + hi + std::max(0.0f, u.above) + 0.01f)
          return false;
      }
    return true;
  };
  float spread = 0.0f;
  if (fits(Vec3::Zero(), spread)) return Vec3::Zero();
  for (int cm = 1; cm <= 30; ++cm)
    for (float sign : {-1.0f, 1.0f}) {
      const Vec3 shift = along * (sign * 0.01f * cm);
      if (fits(shift, spread)) return shift;
    }
  // No move keeps every up point clear: at least stand on one level.
  for (int cm = 0; cm <= 30; ++cm)
    for (float sign : {-1.0f, 1.0f}) {
      const Vec3 shift = along * (sign * 0.01f * cm);
      fits(shift, spread);
      if (spread < 0.02f) return shift;
    }
  return Vec3::Zero();
}

}  // namespace rigless
