#include "preroll_job.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "area_deviation.h"
#include "check_shapes.h"
#include "enclosed_volume.h"
#include "face_areas.h"
#include "linear_blend.h"
#include "procrustes_align.h"
#include "self_intersections.h"

namespace rigless::preroll {

Status PrerollJob::validate() const {
  if (Status s = timing.validate(); !s) return s;
  if (Status s = check_triangle_mesh(neutral, F, "neutral", false); !s) return s;
  if (Status s = check_same_topology(neutral, F, target, Faces(), "target"); !s) return s;
  std::vector<int> frames_seen;
  for (const PrerollShape& v : via) {
    const std::string who = "intermediate shape '" + v.name + "'";
    if (Status s = check_same_topology(neutral, F, v.V, Faces(), who); !s) return s;
    if (v.frame <= timing.hold || v.frame >= timing.frames)
      return Status::error(who + " is at frame " + std::to_string(v.frame) + ": intermediate frames must lie in " +
                           std::to_string(timing.hold + 1) + ".." + std::to_string(timing.frames - 1) +
                           " (after the hold, before the target at frame " + std::to_string(timing.frames) + ")");
    if (std::find(frames_seen.begin(), frames_seen.end(), v.frame) != frames_seen.end())
      return Status::error(who + ": two intermediate shapes at frame " + std::to_string(v.frame));
    frames_seen.push_back(v.frame);
  }
  if (align == AlignMode::matrix) {
    const Eigen::Matrix3d M = user_alignment.linear();
    if (!user_alignment.matrix().allFinite() || !(std::abs(M.determinant()) > 1e-12))
      return Status::error("the alignment matrix must be finite and invertible");
  }
  if (!(near_pi_degrees > 0 && near_pi_degrees <= 180)) return Status::error("near_pi_degrees must be in (0, 180]");
  if (fit_iterations < 0 || fit_iterations > 1000) return Status::error("fit_iterations must be in 0..1000");
  if (shot_next.size()) {
    if (Status s = check_same_topology(neutral, F, shot_next, Faces(), "the shot's next frame"); !s) return s;
    if (!(shot_step > 0 && std::isfinite(shot_step)))
      return Status::error("the shot step (pre-roll fps / shot fps) must be a positive number");
    if (match_frames < 2)
      return Status::error("match_frames must be at least 2 (got " + std::to_string(match_frames) + ")");
    if (timing.settle > 0)
      return Status::error(
          "settle brings the pre-roll to rest at the target, but with the shot's next frame it meets the shot "
          "moving: give one of them");
  }
  return Status::success();
}

Status PrerollJob::prepare() {
  if (Status s = validate(); !s) return s;

  // 2. Pre-transformation of the neutral.
  alignment = Eigen::Affine3d::Identity();
  if (align == AlignMode::rigid || align == AlignMode::similarity)
    procrustes_align(neutral, target, F, align == AlignMode::similarity, alignment);
  else if (align == AlignMode::matrix) alignment = user_alignment;
  Vertices aligned;
  transform_vertices(alignment, neutral, aligned);

  // 3. Keys in frame order.
  std::vector<const PrerollShape*> order;
  for (const PrerollShape& v : via) order.push_back(&v);
  std::sort(order.begin(), order.end(),
            [](const PrerollShape* a, const PrerollShape* b) { return a->frame < b->frame; });
  keys = {aligned};
  key_frames = {timing.hold};
  for (const PrerollShape* v : order) {
    keys.push_back(v->V);
    key_frames.push_back(v->frame);
  }
  keys.push_back(target);
  key_frames.push_back(timing.frames);
  key_times.clear();
  for (int f : key_frames) key_times.push_back(timing.parameter(f));
  for (size_t k = 1; k < key_times.size(); ++k)
    if (!(key_times[k] > key_times[k - 1]))  // an ease can only tie frames that are equal
      return Status::error("frames " + std::to_string(key_frames[k - 1]) + " and " + std::to_string(key_frames[k]) +
                           " map to the same time");

  key_areas_.resize(keys.size());
  key_volumes_.resize(keys.size());
  for (size_t k = 0; k < keys.size(); ++k) {
    face_areas(keys[k], F, key_areas_[k]);
    key_volumes_[k] = enclosed_volume(keys[k], F);
  }
  // Duplicated vertices (UV seams, split normals) that coincide in every key are one vertex for
  // the solve, so the surface does not come apart along its seams; the copies follow their first.
  weld_ = weld_ids(neutral, 1e-9 * bounding_box_diagonal(neutral));
  for (const Vertices& key : keys) {
    const double tolerance = 1e-9 * bounding_box_diagonal(key);
    for (size_t v = 0; v < weld_.size(); ++v)
      if (weld_[v] != static_cast<int>(v) && (key.row(v) - key.row(weld_[v])).norm() > tolerance)
        weld_[v] = static_cast<int>(v);
  }
  welded_F_.resize(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) welded_F_(f, c) = weld_[F(f, c)];
  closed = is_closed(welded_F_);
  key_pairs_.resize(keys.size());
  for (size_t k = 0; k < keys.size(); ++k) intersecting_pairs(keys[k], F, weld_, key_pairs_[k]);

  // 4. Poisson interpolation: decompositions and the one factorisation.
  poisson.F = welded_F_;
  poisson.keys = keys;
  poisson.key_times = key_times;
  poisson.path = path;
  poisson.keep_volume = keep_volume;
  if (Status s = poisson.prepare(); !s) return s;

  // 5. Faces whose rotation nears pi.
  near_pi.clear();
  const double limit = near_pi_degrees * M_PI / 180.0;
  for (size_t s = 0; s + 1 < keys.size(); ++s) {
    NearPiReport r;
    r.segment = static_cast<int>(s);
    r.from_frame = key_frames[s];
    r.to_frame = key_frames[s + 1];
    r.max_angle_degrees = poisson.shortest_angles[s].maxCoeff() * 180.0 / M_PI;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const bool near = poisson.shortest_angles[s][f] >= limit;
      const bool long_way = poisson.segment_angles[s][f] > M_PI;
      r.near_pi_faces += near;
      r.long_way_faces += long_way;
      if (near || long_way) {
        r.faces.push_back(static_cast<int>(f));
        for (int c = 0; c < 3; ++c) r.centre += keys[s + 1].row(F(f, c)).transpose() / 3.0;
      }
    }
    if (r.faces.empty()) continue;
    r.centre /= static_cast<double>(r.faces.size());
    near_pi.push_back(std::move(r));
  }
  given_keys_ = keys;
  given_times_ = key_times;
  given_frames_ = key_frames;
  proposals.clear();
  if (auto_intermediates && !near_pi.empty())
    if (Status s = add_proposals(); !s) return s;

  // 6. Velocity match: the window ends at the target and starts no earlier than the last key before it.
  match_window = 0;
  if (shot_next.size()) {
    const int n = timing.frames, before = key_frames[key_frames.size() - 2];
    match_window = std::min(match_frames, n - before);
    if (match_window < 2)
      return Status::error("matching the shot's velocity needs at least 2 frames between frame " +
                           std::to_string(before) + " (the last key before the target) and the target at frame " +
                           std::to_string(n));
    const Vertices velocity = (shot_next - target) * shot_step;
    Vertices X;
    raw_frame(n - 1, PrerollMethod::poisson, X);
    match_poisson_ = velocity - (target - X);
    raw_frame(n - 1, PrerollMethod::linear, X);
    match_linear_ = velocity - (target - X);
  }
  return Status::success();
}

void PrerollJob::frame(int f, PrerollMethod method, Vertices& X) const {
  raw_frame(f, method, X);
  match_velocity(f, method, X);
}

void PrerollJob::match_velocity(int f, PrerollMethod method, Vertices& X) const {
  const int n = timing.frames, w = match_window;
  if (w < 2 || f <= n - w || f >= n) return;
  const double s = (f - (n - w)) / static_cast<double>(w), last = 1.0 - 1.0 / w;
  const double k = s * s * (s - 1.0) * w / (last * last);
  X += k * (method == PrerollMethod::poisson ? match_poisson_ : match_linear_);
}

void PrerollJob::raw_frame(int f, PrerollMethod method, Vertices& X) const {
  const double u = timing.parameter(f);
  if (method == PrerollMethod::linear) {
    linear_blend(given_keys_, given_times_, u, X);
    return;
  }
  poisson.evaluate(u, X);
  for (size_t v = 0; v < weld_.size(); ++v) X.row(v) = X.row(weld_[v]);
}

FrameMeasures PrerollJob::measure(int f, const Vertices& X, Eigen::VectorXd* dev) const {
  FrameMeasures m;
  m.segment = key_segment(given_times_, timing.parameter(f), m.t);
  Eigen::VectorXd A, d;
  face_areas(X, F, A);
  area_deviation(key_areas_[m.segment], key_areas_[m.segment + 1], m.t, A, d);
  m.area_p95 = quantile(d, 0.95);
  m.area_max = d.maxCoeff();
  m.area_total = A.sum();
  m.volume = enclosed_volume(X, F);
  const double ref = (1.0 - m.t) * key_volumes_[m.segment] + m.t * key_volumes_[m.segment + 1];
  m.volume_deviation = std::abs(ref) > 0 ? std::abs(m.volume - ref) / std::abs(ref) : 0.0;
  if (dev) *dev = std::move(d);
  return m;
}

bool PrerollJob::self_intersections(int f, const Vertices& X, SelfIntersectionReport& out) const {
  double t = 0.0;
  const int k = key_segment(given_times_, timing.parameter(f), t);
  std::vector<uint64_t> pairs, known, fresh;
  intersecting_pairs(X, F, weld_, pairs);
  std::set_union(key_pairs_[k].begin(), key_pairs_[k].end(), key_pairs_[k + 1].begin(), key_pairs_[k + 1].end(),
                 std::back_inserter(known));
  std::set_difference(pairs.begin(), pairs.end(), known.begin(), known.end(), std::back_inserter(fresh));
  out = SelfIntersectionReport();
  out.frame = f;
  out.pairs = static_cast<int>(fresh.size());
  for (uint64_t p : fresh) {
    out.faces.push_back(static_cast<int>(p >> 32));
    out.faces.push_back(static_cast<int>(p & 0xffffffffu));
  }
  std::sort(out.faces.begin(), out.faces.end());
  out.faces.erase(std::unique(out.faces.begin(), out.faces.end()), out.faces.end());
  for (int face : out.faces)
    for (int c = 0; c < 3; ++c) out.centre += X.row(F(face, c)).transpose() / (3.0 * out.faces.size());
  return !fresh.empty();
}

Status PrerollJob::make_proposal(const PoissonInterpolator& I, int segment, Proposal& out) const {
  const int a = given_frames_[segment], b = given_frames_[segment + 1];
  if (b - a < 2)
    return Status::error("frames " + std::to_string(a) + " and " + std::to_string(b) +
                         " have no frame between them for an intermediate shape: use more frames");
  // The in-between frame whose faces' areas deviate most (p95), as the sign-consistent path gives it.
  Vertices X;
  Eigen::VectorXd A, dev;
  out = Proposal();
  out.segment = segment;
  out.area_p95_before = -1.0;
  for (int f = a + 1; f < b; ++f) {
    const double u = timing.parameter(f),
                 t = (u - given_times_[segment]) / (given_times_[segment + 1] - given_times_[segment]);
    I.evaluate(u, X);
    face_areas(X, welded_F_, A);
    area_deviation(key_areas_[segment], key_areas_[segment + 1], t, A, dev);
    const double p95 = quantile(dev, 0.95);
    if (p95 > out.area_p95_before) {
      out.area_p95_before = p95;
      out.frame = f;
      out.V = X;
    }
  }
  // Its faces' rotations made to agree (rigid fitting with the interpolated stretches).
  const double u = timing.parameter(out.frame);
  I.fit_rigid(u, fit_iterations, out.V);
  for (size_t v = 0; v < weld_.size(); ++v) out.V.row(v) = out.V.row(weld_[v]);
  const double t = (u - given_times_[segment]) / (given_times_[segment + 1] - given_times_[segment]);
  face_areas(out.V, F, A);
  area_deviation(key_areas_[segment], key_areas_[segment + 1], t, A, dev);
  out.area_p95_after = quantile(dev, 0.95);
  return Status::success();
}

Status PrerollJob::add_proposals() {
  // poisson holds the given keys here; the proposals take their sign-consistent paths.
  if (path != RotationPath::consistent) {
    poisson.path = RotationPath::consistent;
    if (Status s = poisson.prepare_keys(); !s) return s;
  }
  for (const NearPiReport& r : near_pi) {
    Proposal p;
    if (r.to_frame - r.from_frame < 2) continue;  // no frame for it: the warning stays
    if (Status s = make_proposal(poisson, r.segment, p); !s) return s;
    proposals.push_back(std::move(p));
  }
  poisson.path = path;
  if (proposals.empty()) return path == RotationPath::consistent ? Status::success() : poisson.prepare_keys();
  // Keys in frame order: the given ones with the proposals between them.
  std::vector<std::pair<int, const Vertices*>> order;
  for (size_t k = 0; k < given_keys_.size(); ++k) order.push_back({given_frames_[k], &given_keys_[k]});
  for (const Proposal& p : proposals) order.push_back({p.frame, &p.V});
  std::sort(order.begin(), order.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  keys.clear();
  key_frames.clear();
  key_times.clear();
  for (const auto& [frame, V] : order) {
    keys.push_back(*V);
    key_frames.push_back(frame);
    key_times.push_back(timing.parameter(frame));
  }
  poisson.keys = keys;
  poisson.key_times = key_times;
  return poisson.prepare_keys();
}

Status PrerollJob::propose_intermediate(int segment, Proposal& out) const {
  if (!poisson.prepared()) return Status::error("propose_intermediate: the job is not prepared");
  if (segment < 0 || segment + 1 >= static_cast<int>(given_keys_.size()))
    return Status::error("no key segment " + std::to_string(segment));
  for (const Proposal& p : proposals)
    if (p.segment == segment) return (out = p), Status::success();
  if (path == RotationPath::consistent && proposals.empty()) return make_proposal(poisson, segment, out);
  PoissonInterpolator consistent;  // the given keys on sign-consistent paths (factorised again)
  consistent.F = welded_F_;
  consistent.keys = given_keys_;
  consistent.key_times = given_times_;
  consistent.path = RotationPath::consistent;
  consistent.keep_volume = keep_volume;
  if (Status s = consistent.prepare(); !s) return s;
  return make_proposal(consistent, segment, out);
}

}  // namespace rigless::preroll
