#include "cross_section.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace rigless::autorig {

namespace {

uint64_t edge_key(uint32_t a, uint32_t b) { return static_cast<uint64_t>(std::min(a, b)) << 32 | std::max(a, b); }

}  // namespace

void cut_mesh(const BodyMesh& body, const Vec3& origin, const Vec3& normal, std::vector<Ring>& out) {
  out.clear();
  const size_t nv = body.positions.size();
  std::vector<float> side(nv);
  for (size_t v = 0; v < nv; ++v) {
    const float s = normal.dot(body.positions[v] - origin);
    side[v] = s == 0.0f ? 1e-30f : s;  // a vertex on the plane counts as above it
  }
  // Each cut triangle gives a segment from the edge where it goes down to the edge where it
  // comes up (following the triangle's winding), so segments chain head to tail.
  struct Segment {
    uint64_t from, to;
    RingCrossing from_crossing;
    uint32_t face;
  };
  std::vector<Segment> segments;
  std::unordered_map<uint64_t, size_t> starts;  // edge -> segment starting there
  for (size_t f = 0; f < body.triangles.size(); ++f) {
    const Triangle& t = body.triangles[f];
    int down = -1, up = -1;
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      if (side[a] > 0 && side[b] < 0) down = k;
      if (side[a] < 0 && side[b] > 0) up = k;
    }
    if (down < 0 || up < 0) continue;
    const uint32_t a = t[down], b = t[(down + 1) % 3];
    RingCrossing c;
    c.a = a;
    c.b = b;
    c.t = side[a] / (side[a] - side[b]);
    const Segment s{edge_key(a, b), edge_key(t[up], t[(up + 1) % 3]), c, static_cast<uint32_t>(f)};
    starts[s.from] = segments.size();
    segments.push_back(s);
  }
  std::vector<char> done(segments.size(), 0);
  std::unordered_map<uint64_t, size_t> ends;  // edge -> segment ending there (to find chain starts)
  for (size_t i = 0; i < segments.size(); ++i) ends[segments[i].to] = i;
  auto walk = [&](size_t first) {
    Ring ring;
    size_t i = first;
    while (!done[i]) {
      done[i] = 1;
      ring.crossings.push_back(segments[i].from_crossing);
      ring.faces.push_back(segments[i].face);
      auto next = starts.find(segments[i].to);
      if (next == starts.end()) return ring;  // runs off an open boundary
      i = next->second;
    }
    ring.closed = i == first;
    return ring;
  };
  // Open chains first, from their starts, so they are not entered half way.
  for (size_t i = 0; i < segments.size(); ++i)
    if (!done[i] && starts.count(segments[i].from) && !ends.count(segments[i].from)) out.push_back(walk(i));
  for (size_t i = 0; i < segments.size(); ++i)
    if (!done[i]) out.push_back(walk(i));
}

void ring_points(const Ring& ring, const std::vector<Vec3>& positions, std::vector<Vec3>& out) {
  out.resize(ring.crossings.size());
  for (size_t i = 0; i < ring.crossings.size(); ++i) {
    const RingCrossing& c = ring.crossings[i];
    out[i] = (1.0f - c.t) * positions[c.a] + c.t * positions[c.b];
  }
}

Vec3 ring_centroid(const std::vector<Vec3>& points) {
  if (points.empty()) return Vec3::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Vec3& p : points) mean += p.cast<double>();
  mean /= static_cast<double>(points.size());
  Eigen::Vector3d newell = Eigen::Vector3d::Zero();
  const size_t n = points.size();
  for (size_t i = 0; i < n; ++i) newell += points[i].cast<double>().cross(points[(i + 1) % n].cast<double>());
  if (newell.norm() < 1e-20) return mean.cast<float>();
  const Eigen::Vector3d axis = newell.normalized();
  double area = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = points[i].cast<double>(), q = points[(i + 1) % n].cast<double>();
    const double a = 0.5 * axis.dot((p - mean).cross(q - mean));
    area += a;
    sum += a * (mean + p + q) / 3.0;
  }
  if (std::abs(area) < 1e-20) return mean.cast<float>();
  return (sum / area).cast<float>();
}

int pick_ring(const std::vector<Ring>& rings, const std::vector<Vec3>& positions, const Vec3& point, const Vec3& normal,
              float max_distance) {
  // Plane basis for the winding test.
  const Vec3 u = normal.unitOrthogonal(), w = normal.cross(u);
  int best_enclosing = -1, best_near = -1;
  float best_area = -1, best_distance = std::numeric_limits<float>::max();
  std::vector<Vec3> pts;
  for (size_t r = 0; r < rings.size(); ++r) {
    ring_points(rings[r], positions, pts);
    const size_t n = pts.size();
    if (n < 3) continue;
    double winding = 0, area = 0;
    float nearest = std::numeric_limits<float>::max();
    for (size_t i = 0; i < n; ++i) {
      const Vec3 a = pts[i] - point, b = pts[(i + 1) % n] - point;
      const double ax = a.dot(u), ay = a.dot(w), bx = b.dot(u), by = b.dot(w);
      winding += std::atan2(ax * by - ay * bx, ax * bx + ay * by);
      area += 0.5 * (ax * by - ay * bx);
      nearest = std::min(nearest, a.norm());
    }
    const bool encloses = rings[r].closed && std::abs(winding) > 3.14159;
    if (encloses && std::abs(area) > best_area) {
      best_area = static_cast<float>(std::abs(area));
      best_enclosing = static_cast<int>(r);
    }
    if (nearest < best_distance) {
      best_distance = nearest;
      best_near = static_cast<int>(r);
    }
  }
  if (best_enclosing >= 0) return best_enclosing;
  return best_distance <= max_distance ? best_near : -1;
}

Quat ring_rotation(const std::vector<Vec3>& rest, const std::vector<Vec3>& posed) {
  const size_t n = std::min(rest.size(), posed.size());
  if (n < 3) return Quat::Identity();
  Eigen::Vector3d cr = Eigen::Vector3d::Zero(), cp = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    cr += rest[i].cast<double>();
    cp += posed[i].cast<double>();
  }
  cr /= static_cast<double>(n);
  cp /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) cov += (posed[i].cast<double>() - cp) * (rest[i].cast<double>() - cr).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1;
  const Eigen::Matrix3d r = svd.matrixU() * d * svd.matrixV().transpose();
  return Quat(r.cast<float>()).normalized();
}

}  // namespace rigless::autorig
