#include "bone_heat.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "cmu_skeleton.h"

namespace rigless::autorig {

namespace {

enum Part { kTorso, kLeftLeg, kRightLeg, kLeftArm, kRightArm, kNoPart };

Part part_of(int joint) {
  if (joint >= kLHipJoint && joint <= kLToes) return kLeftLeg;
  if (joint >= kRHipJoint && joint <= kRToes) return kRightLeg;
  if (joint >= kLClavicle && joint <= kLHand) return kLeftArm;
  if (joint >= kRClavicle && joint <= kRHand) return kRightArm;
  return kTorso;
}

// Bones a vertex of the part may be nearest to: its own and those across the part's border.
bool candidate(Part part, int joint) {
  const Part p = part_of(joint);
  if (part == kNoPart || p == part) return part != kTorso || (joint != kLToes && joint != kRToes);
  if (part == kTorso)
    return joint == kLHipJoint || joint == kRHipJoint || joint == kLFemur || joint == kRFemur || joint == kLClavicle ||
           joint == kRClavicle || joint == kLHumerus || joint == kRHumerus;
  return p == kTorso && (joint == kLowerBack || joint == kThorax || joint == kUpperBack);
}

float segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const float t = std::clamp(d.dot(p - a) / std::max(d.squaredNorm(), 1e-20f), 0.0f, 1.0f);
  return (p - (a + t * d)).norm();
}

}  // namespace

Status BoneHeatJob::validate() const {
  if (!rig || rig->skeleton.joint_count() == 0)
    return Status::error("no rest skeleton to skin (run Skeleton Rest first)");
  return Status::success();
}

Status BoneHeatJob::run(SkinWeights& out) const {
  Status s = validate();
  if (!s) return s;
  const AutoRig& r = *rig;
  const std::vector<Vec3>& P = r.body.positions;
  const int nv = static_cast<int>(P.size()), J = r.skeleton.joint_count();
  const float h = r.frame.height;
  std::vector<int> bones;
  for (int j = 0; j < J; ++j)
    if ((r.tips_model[j] - r.joints_model[j]).norm() > 1e-3f * h) bones.push_back(j);

  // Body parts grown over the surface (Dijkstra on edge lengths) from the rings' vertices.
  std::vector<std::vector<std::pair<int, float>>> adjacency(nv);
  for (const Triangle& t : r.body.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const float len = (P[a] - P[b]).norm();
      adjacency[a].push_back({b, len});
      adjacency[b].push_back({a, len});
    }
  std::vector<float> dist(nv, std::numeric_limits<float>::max());
  std::vector<Part> part(nv, kNoPart);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (const RecordedRing& ring : r.rings) {
    if (ring.purpose == "thigh 40%" || ring.purpose == "upper arm 40%") continue;  // leave the joints' border free
    for (const RingCrossing& c : ring.ring.crossings)
      for (uint32_t v : {c.a, c.b})
        if (dist[v] > 0) {
          dist[v] = 0;
          part[v] = part_of(ring.joint);
          queue.push({0.0f, static_cast<int>(v)});
        }
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    for (const auto& [w, len] : adjacency[v])
      if (d + len < dist[w]) {
        dist[w] = d + len;
        part[w] = part[v];
        queue.push({dist[w], w});
      }
  }

  // Nearest bone per vertex and the diagonal H.
  std::vector<int> nearest(nv, bones.front());
  Eigen::VectorXd heat(nv);
  for (int v = 0; v < nv; ++v) {
    float best = std::numeric_limits<float>::max();
    for (int j : bones) {
      if (!candidate(part[v], j)) continue;
      const float d = segment_distance(P[v], r.joints_model[j], r.tips_model[j]);
      if (d < best) best = d, nearest[v] = j;
    }
    const double d = std::max(static_cast<double>(best), 1e-3 * h);
    heat[v] = 1.0 / (d * d);
  }

  // Cotangent stiffness (negative cotangents clamped to zero so weights stay in [0, 1]) and
  // lumped masses.
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd mass = Eigen::VectorXd::Constant(nv, 1e-12 * h * h);
  for (const Triangle& t : r.body.triangles) {
    const Eigen::Vector3d p[3] = {P[t[0]].cast<double>(), P[t[1]].cast<double>(), P[t[2]].cast<double>()};
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (area <= 0) continue;
    for (int k = 0; k < 3; ++k) {
      mass[t[k]] += area / 3.0;
      const int i = t[(k + 1) % 3], j = t[(k + 2) % 3];
      const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      const double cot = std::max(0.0, u.dot(w) / u.cross(w).norm()) * 0.5;
      entries.push_back({i, j, -cot});
      entries.push_back({j, i, -cot});
      entries.push_back({i, i, cot});
      entries.push_back({j, j, cot});
    }
  }
  for (int v = 0; v < nv; ++v) entries.push_back({v, v, mass[v] * heat[v]});
  Eigen::SparseMatrix<double> A(nv, nv);
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success) return Status::error("bone heat: the diffusion system could not be factorised");

  // Solve per bone; keep the 4 largest weights per vertex.
  std::vector<std::array<std::pair<float, int>, 4>> top(nv);
  for (auto& t : top) t.fill({0.0f, 0});
  Eigen::VectorXd rhs(nv);
  for (int j : bones) {
    for (int v = 0; v < nv; ++v) rhs[v] = nearest[v] == j ? mass[v] * heat[v] : 0.0;
    const Eigen::VectorXd w = solver.solve(rhs);
    for (int v = 0; v < nv; ++v) {
      const float x = std::isfinite(w[v]) ? static_cast<float>(std::clamp(w[v], 0.0, 1.0)) : 0.0f;
      auto& t = top[v];
      if (x <= t[3].first) continue;
      t[3] = {x, j};
      std::sort(t.begin(), t.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    }
  }
  const int ninput = r.body.input_vertex_count;
  out.joints.assign(ninput, {0, 0, 0, 0});
  out.weights.assign(ninput, {1, 0, 0, 0});
  for (int i = 0; i < ninput; ++i) {
    // A smaller shell's vertex takes the weights of its nearest body vertex; a vertex no triangle
    // uses follows the root.
    const uint32_t v = r.body.weld[i] != kUnused ? r.body.weld[i]
                       : r.shell_nearest.empty() ? kUnused
                                                 : r.shell_nearest[i];
    if (v == kUnused) continue;
    const auto& t = top[v];
    const float sum = t[0].first + t[1].first + t[2].first + t[3].first;
    if (!(sum > 1e-6f)) {
      out.joints[i] = {static_cast<uint16_t>(nearest[v]), 0, 0, 0};
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      out.joints[i][k] = static_cast<uint16_t>(t[k].second);
      out.weights[i][k] = t[k].first / sum;
    }
  }
  return Status::success();
}

}  // namespace rigless::autorig
