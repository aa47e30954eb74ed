#include "capture_floor.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace rigless {

int first_analysed_frame(const ClipMotion& m, int root) {
  if (m.frames < 4) return 0;
  // Largest root-relative joint displacement between consecutive frames.
  auto jump = [&](int f) {
    float d = 0.0f;
    const Vec3 r0 = m.position(f, root), r1 = m.position(f + 1, root);
    for (int j = 0; j < m.joints; ++j) d = std::max(d, ((m.position(f + 1, j) - r1) - (m.position(f, j) - r0)).norm());
    return d;
  };
  std::vector<float> jumps;
  for (int f = 1; f + 1 < m.frames; ++f) jumps.push_back(jump(f));
  std::nth_element(jumps.begin(), jumps.begin() + jumps.size() / 2, jumps.end());
  const float typical = jumps[jumps.size() / 2];
  const float first = jump(0);
  return first > 0.1f && first > 10.0f * typical ? 1 : 0;
}

Status fit_capture_floor(const std::vector<std::vector<Vec3>>& tracks, int first, float fps, float speed_threshold,
                         FloorLevel floor_level, float height, CaptureFloor& out_floor,
                         std::vector<float>& out_clearance) {
  const int P = static_cast<int>(tracks.size());
  if (P == 0) return Status::error("capture floor: no foot points");
  struct Sample {
    int point;
    Vec3 p;
  };
  std::vector<Sample> candidates;
  std::vector<float> level(P);
  for (int k = 0; k < P; ++k) {
    const std::vector<float> speed = track_speed(tracks[k], fps, first, false);
    std::vector<float> heights;
    for (int f = first; f < static_cast<int>(tracks[k].size()); ++f)
      if (speed[f] < speed_threshold) {
        candidates.push_back({k, tracks[k][f]});
        heights.push_back(tracks[k][f].y());
      }
    if (heights.empty())
      return Status::error("capture floor: a foot point never moves slower than " + std::to_string(speed_threshold) +
                           " m/s, so the clip shows no contact");
    std::nth_element(heights.begin(), heights.begin() + heights.size() / 10, heights.end());
    level[k] = heights[heights.size() / 10];
  }
  // The pivot: the middle of the candidates, so the fit and the levels do not depend on where
  // the clip stands (and the ridge below weighs the same there).
  double px = 0.0, pz = 0.0;
  for (const Sample& s : candidates) px += s.p.x(), pz += s.p.z();
  const float pivot_x = static_cast<float>(px / candidates.size()),
              pivot_z = static_cast<float>(pz / candidates.size());
  for (Sample& s : candidates) s.p -= Vec3(pivot_x, 0.0f, pivot_z);
  // Unknowns [slope_x, slope_z, level_0 .. level_P-1]; a light ridge on the slopes keeps the fit
  // defined when all contacts lie along one line (a straight walk constrains side tilt weakly).
  const float band = 0.03f;
  float sx = 0.0f, sz = 0.0f;
  for (int round = 0; round < 4; ++round) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 + P, 2 + P);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(2 + P);
    int used = 0;
    for (const Sample& s : candidates) {
      const float r = s.p.y() - (sx * s.p.x() + sz * s.p.z() + level[s.point]);
      if (r > band) continue;
      // A += row row^T and b += row y for row = [x, z, 0 .. 1 (this point) .. 0]: its three
      // non-zero entries only (the zeros add nothing).
      const double x = s.p.x(), z = s.p.z(), y = s.p.y();
      const int k = 2 + s.point;
      A(0, 0) += x * x, A(0, 1) += x * z, A(1, 0) += z * x, A(1, 1) += z * z;
      A(0, k) += x, A(k, 0) += x, A(1, k) += z, A(k, 1) += z, A(k, k) += 1.0;
      b[0] += x * y, b[1] += z * y, b[k] += y;
      ++used;
    }
    const double ridge = 1e-3 * std::max(used, 1);
    A(0, 0) += ridge;
    A(1, 1) += ridge;
    for (int k = 0; k < P; ++k) A(2 + k, 2 + k) += 1e-9;  // a point with no kept sample keeps its level
    const Eigen::VectorXd x = A.ldlt().solve(b);
    if (!x.allFinite()) return Status::error("capture floor: the contact samples do not determine a plane");
    sx = static_cast<float>(x[0]);
    sz = static_cast<float>(x[1]);
    for (int k = 0; k < P; ++k)
      if (std::fabs(A(2 + k, 2 + k)) > 1e-6) level[k] = static_cast<float>(x[2 + k]);
  }
  const float lowest = *std::min_element(level.begin(), level.end());
  const float offset = floor_level == FloorLevel::file ? 0.0f : floor_level == FloorLevel::contacts ? lowest : height;
  out_floor = CaptureFloor{sx, sz, offset, pivot_x, pivot_z, floor_level, lowest};
  out_clearance.resize(P);
  for (int k = 0; k < P; ++k) out_clearance[k] = level[k] - offset;
  return Status::success();
}

}  // namespace rigless
