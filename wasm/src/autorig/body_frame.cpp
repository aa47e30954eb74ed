#include "body_frame.h"

#include <algorithm>
#include <cmath>

namespace rigless::autorig {

namespace {

constexpr int kGrid = 48;

// Surface samples (vertices and triangle centroids), so sparse regions still mark the grid.
std::vector<Vec3> surface_samples(const BodyMesh& body) {
  std::vector<Vec3> s = body.positions;
  s.reserve(body.positions.size() + body.triangles.size());
  for (const Triangle& t : body.triangles)
    s.push_back((body.positions[t[0]] + body.positions[t[1]] + body.positions[t[2]]) / 3.0f);
  return s;
}

// Fraction of the silhouette on the (a, b) plane that its mirror across the middle of a misses.
float mirror_mismatch(const std::vector<Vec3>& samples, const Vec3& lo, const Vec3& hi, int a, int b) {
  std::vector<char> grid(kGrid * kGrid, 0);
  for (const Vec3& p : samples) {
    const int i = std::clamp(static_cast<int>((p[a] - lo[a]) / (hi[a] - lo[a]) * kGrid), 0, kGrid - 1);
    const int j = std::clamp(static_cast<int>((p[b] - lo[b]) / (hi[b] - lo[b]) * kGrid), 0, kGrid - 1);
    grid[i * kGrid + j] = 1;
  }
  int filled = 0, missed = 0;
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      filled += grid[i * kGrid + j];
      missed += grid[i * kGrid + j] && !grid[(kGrid - 1 - i) * kGrid + j];
    }
  return filled ? static_cast<float>(missed) / filled : 1.0f;
}

}  // namespace

Status detect_body_frame(const BodyMesh& body, BodyFrame& out) {
  out = BodyFrame{};
  const std::vector<Vec3> samples = surface_samples(body);
  Vec3 lo = samples[0], hi = samples[0];
  for (const Vec3& p : samples) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 extent = hi - lo;
  if (extent.minCoeff() <= 0) return Status::error("the mesh is flat: no standing figure");
  int lateral = 0;
  float best = 2;
  for (int a = 0; a < 3; ++a) {
    const float score =
        mirror_mismatch(samples, lo, hi, a, (a + 1) % 3) + mirror_mismatch(samples, lo, hi, a, (a + 2) % 3);
    if (score < best) {
      best = score;
      lateral = a;
    }
  }
  if (best > 0.5f)
    return Status::error("the mesh has no left-right mirror symmetry along any axis: not a standing human");
  int vertical = (lateral + 1) % 3, depth = (lateral + 2) % 3;
  if (extent[depth] > extent[vertical]) std::swap(vertical, depth);
  // Up: the end slice (3% of the height) that spreads wider left-right holds the feet.
  const float h = extent[vertical], slice = 0.03f * h;
  float lo_min = hi[lateral], lo_max = lo[lateral], hi_min = hi[lateral], hi_max = lo[lateral];
  for (const Vec3& p : samples) {
    if (p[vertical] < lo[vertical] + slice)
      lo_min = std::min(lo_min, p[lateral]), lo_max = std::max(lo_max, p[lateral]);
    if (p[vertical] > hi[vertical] - slice)
      hi_min = std::min(hi_min, p[lateral]), hi_max = std::max(hi_max, p[lateral]);
  }
  const float up_sign = (lo_max - lo_min) >= (hi_max - hi_min) ? 1.0f : -1.0f;
  const float floor = up_sign > 0 ? lo[vertical] : hi[vertical];
  // Facing: the feet (lowest 4%) reach forward of the shins (8% to 20% of the height).
  double feet = 0, shins = 0;
  int nfeet = 0, nshins = 0;
  for (const Vec3& p : samples) {
    const float y = up_sign * (p[vertical] - floor);
    if (y < 0.04f * h) feet += p[depth], ++nfeet;
    else if (y > 0.08f * h && y < 0.2f * h) shins += p[depth], ++nshins;
  }
  if (!nfeet || !nshins)
    return Status::error("no feet and shins found at the bottom of the mesh: not a standing human");
  const float facing_sign = feet / nfeet >= shins / nshins ? 1.0f : -1.0f;
  out.up = up_sign * Vec3::Unit(vertical);
  out.facing = facing_sign * Vec3::Unit(depth);
  out.left = out.up.cross(out.facing);
  out.height = h;
  out.depth = extent[depth];
  out.width = extent[lateral];
  Vec3 origin = 0.5f * (lo + hi);
  origin[vertical] = floor;
  out.origin = origin;
  return Status::success();
}

}  // namespace rigless::autorig
