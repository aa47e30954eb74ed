#include "adapt.h"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../core/fk.h"
#include "../ik/fabrik_solver.h"
#include "ankle_targets.h"
#include "balance.h"
#include "detached_leg.h"
#include "figure_units.h"
#include "hip_target.h"
#include "in_place.h"
#include "leg_bend.h"
#include "motion.h"
#include "root_projection.h"
#include "toe_bend.h"

namespace rigless {
namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ProjectOptions project_options(const TerrainParams& p) {
  ProjectOptions o;
  o.direction = p.ray_direction;
  o.window_above = p.ray_window_above;
  o.window_below = p.ray_window_below;
  return o;
}

// Adds a model-space translation to a joint by changing its local translation.
void translate_model(const Skeleton& sk, const std::vector<Mat4>& model, int joint, const Vec3& delta_model,
                     std::vector<Transform>& local) {
  const int p = sk.parents[joint];
  const Vec3 d = p < 0 ? delta_model : Vec3(model[p].block<3, 3>(0, 0).inverse() * delta_model);
  local[joint].translation += d;
}

// Knees bend forward only: FABRIK may fold a knee to any side of the hip-ankle line, so the leg
// is turned about that line (which keeps the ankle where it is) until the knee points where the
// input's knee pointed; the ankle then gets its target rotation back.
void swivel_knee(const Skeleton& sk, const ClipMotion& input, int f, const Leg& leg, const Quat& ankle_model_rot,
                 std::vector<Transform>& local, std::vector<Mat4>& model) {
  local_to_model(sk, local, model);
  auto pos = [&](int j) { return Vec3(model[j].block<3, 1>(0, 3)); };
  const Vec3 u = pos(leg.upper), k = pos(leg.knee), a = pos(leg.ankle);
  const Vec3 axis = (a - u).normalized();
  // The input's bend axis, carried over to the output's hip-ankle line: pole = axis x bend axis.
  const Vec3 iu = input.position(f, leg.upper), ik = input.position(f, leg.knee), ia = input.position(f, leg.ankle);
  const Vec3 bend_in = (ik - iu).cross(ia - ik);
  const Vec3 have = (k - u) - axis * (k - u).dot(axis);
  if (bend_in.norm() >= 1e-3f * leg.length * leg.length && have.norm() >= 1e-3f * leg.length) {  // else straight
    const Vec3 want = axis.cross(bend_in.normalized());
    const float angle = std::atan2(axis.dot(have.cross(want)), have.dot(want));
    const Quat turn(Eigen::AngleAxisf(angle, axis));
    set_model_rotation(sk, model, leg.upper, turn * rotation_of(model[leg.upper]), local);
    local_to_model(sk, local, model);
  }
  // Also on a straight leg: FABRIK's own foot rotation turned a standing foot 4 degrees off its
  // locks (CMU 131_01 standing at the end on the slope: the ball slid 5.6 mm).
  local[leg.ankle].rotation = (rotation_of(model[leg.knee]).inverse() * ankle_model_rot).normalized();
}

bool in_range(float v, float lo, float hi) { return v >= lo && v <= hi; }

// Contacts farther than this from the file's floor hint at an offset root.
constexpr float kFloorWarnDistance = 0.03f;

std::string centimetres(float metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f cm", metres * 100.0f);
  return buf;
}

std::string floor_note(const CaptureFloor& floor) {
  const char* level = floor.level == FloorLevel::file       ? "the file's floor (y = 0)"
                      : floor.level == FloorLevel::contacts ? "the lowest foot contact"
                                                            : "the given height";
  char buf[160];
  std::snprintf(buf, sizeof buf, "capture floor: level from %s at %.3f m, tilt %.2f%% along x and %.2f%% along z", level,
                floor.offset, floor.slope_x * 100.0f, floor.slope_z * 100.0f);
  return buf;
}

}  // namespace

Status analyse_clip(const Skeleton& sk, const Clip& clip, const TerrainParams& params, const std::vector<FootSpec>& feet,
                    const std::vector<ContactTag>& tags, TerrainAnalysis& out) {
  out = TerrainAnalysis{};
  Status s = map_feet(sk, feet, out.feet);
  if (!s) return s;
  const float unit = figure_metres_per_unit(out.feet);
  if (unit != 1.0f) {  // analysed in metres, reported in the figure's units
    Skeleton scaled = sk;
    Clip c = clip;
    scale_skeleton(scaled, unit);
    scale_clip(c, unit);
    FootMap fm = out.feet;
    s = analyse_clip(scaled, c, params, feet, tags, out);
    if (!s) return s;
    fm.notes = out.feet.notes;
    fm.notes.push_back("figure legs are " + std::to_string(fm.legs[0].length) + " units long: analysed in metres at " +
                       std::to_string(unit) + " m per unit (thresholds and quality figures in metres)");
    out.feet = fm;
    out.floor.offset /= unit;
    out.floor.lowest_contact /= unit;
    for (float& c : out.clearance) c /= unit;
    return Status::success();
  }
  ClipMotion motion;
  evaluate_motion(sk, clip, motion);
  out.first_frame = first_analysed_frame(motion, out.feet.hip);
  if (out.first_frame > 0) out.feet.notes.push_back("frame 0 is an added T-pose: left out of the analysis");
  for (int l = 0; l < static_cast<int>(out.feet.legs.size()); ++l)
    for (int i = 0; i < static_cast<int>(out.feet.legs[l].points.size()); ++i) {
      out.point_leg.push_back(l);
      out.point_slot.push_back(i);
    }
  ContactOptions co;
  co.speed_threshold = params.speed_threshold;
  co.height_threshold = params.height_threshold;
  co.median_window = params.median_window;
  co.settle_height = 0.2f * params.height_threshold;
  auto detect = [&]() -> Status {
    std::vector<std::vector<Vec3>> tracks;
    for (int k = 0; k < out.point_count(); ++k) tracks.push_back(point_track(motion, out.point(k)));
    Status st = fit_capture_floor(tracks, out.first_frame, clip.fps, params.speed_threshold, params.floor_level,
                                  params.floor_height, out.floor, out.clearance);
    if (!st) return st;
    std::vector<std::vector<float>> heights(tracks.size());
    for (size_t k = 0; k < tracks.size(); ++k) {
      heights[k].resize(tracks[k].size());
      for (size_t f = 0; f < tracks[k].size(); ++f)
        heights[k][f] = tracks[k][f].y() - out.floor.height(tracks[k][f]) - out.clearance[k];
    }
    detect_contacts(tracks, heights, out.first_frame, clip.fps, co, tags, out.down);
    return Status::success();
  };
  s = detect();
  if (!s) return s;
  // A derived heel placed from the rest pose is then set on the sole by the first contacts: on
  // the first frame its whole foot is down, it is lowered to the clearance of the foot's lowest
  // other point, and the analysis runs again with it.
  bool moved = false;
  for (int k = 0, k0 = 0; k < out.point_count(); ++k) {
    if (out.point_slot[k] == 0) k0 = k;
    FootPoint& heel = out.feet.legs[out.point_leg[k]].points[out.point_slot[k]];
    const int P = static_cast<int>(out.feet.legs[out.point_leg[k]].points.size());
    if (!heel.derived || P < 2) continue;
    float other = 1e30f;
    for (int i = 1; i < P; ++i) other = std::min(other, out.clearance[k0 + i]);
    const float drop = out.clearance[k] - other;
    if (drop < 1e-3f) continue;
    for (int f = out.first_frame; f < motion.frames; ++f) {
      bool all = true;
      for (int i = 0; i < P; ++i) all = all && out.down[k0 + i][f];
      if (!all) continue;
      const Vec3 p = motion.point(f, heel) - Vec3(0, drop, 0);
      heel.offset_local = (motion.at(f, heel.joint).inverse() * p.homogeneous()).head<3>();
      out.feet.notes.push_back("heel of '" + heel.name + "' set on the sole by its first contact (frame " +
                               std::to_string(f) + "), " + std::to_string(drop) + " m lower than from the rest pose");
      moved = true;
      break;
    }
  }
  if (moved) s = detect();
  if (!s) return s;
  out.feet.notes.push_back(floor_note(out.floor));
  if (std::fabs(out.floor.lowest_contact) > kFloorWarnDistance)
    out.feet.notes.push_back("warning: the feet's lowest contacts sit " + centimetres(out.floor.lowest_contact) +
                             " off the file's floor (y = 0); if the clip was exported with an offset root, set floorLevel to contacts");
  return Status::success();
}

Status TerrainAdaptJob::validate() const {
  if (!input) return Status::error("adapt: no input clip");
  if (!ground || ground->triangles.empty()) return Status::error("adapt: the ground has no triangles");
  if (clip_index < 0 || clip_index >= static_cast<int>(input->clips.size()))
    return Status::error("adapt: the input has no clip " + std::to_string(clip_index));
  const Clip& c = input->clips[clip_index];
  if (c.frame_count < 3) return Status::error("adapt: clip '" + c.name + "' has fewer than 3 frames");
  const TerrainParams& p = params;
  struct Check {
    const char* name;
    bool ok;
  } checks[] = {
      {"speedThreshold", in_range(p.speed_threshold, 0.01f, 10.0f)},
      {"heightThreshold", in_range(p.height_threshold, 0.001f, 1.0f)},
      {"medianWindow", p.median_window >= 1 && p.median_window <= 61},
      {"floorHeight", in_range(p.floor_height, -100.0f, 100.0f)},
      {"rootHalflife", in_range(p.root_halflife, 0.0f, 2.0f)},
      {"hipHalflife", in_range(p.hip_halflife, 0.0f, 2.0f)},
      {"blendIn", p.blend_in >= 0 && p.blend_in <= 120},
      {"blendOut", p.blend_out >= 0 && p.blend_out <= 120},
      {"clearance", in_range(p.clearance, 0.0f, 0.5f)},
      {"stretchMin", in_range(p.stretch_min, 0.5f, 1.0f)},
      {"stretchMax", in_range(p.stretch_max, 1.0f, 2.0f)},
      {"balanceGain", in_range(p.balance_gain, 0.0f, 2.0f)},
      {"forwardSpeed", in_range(p.forward_speed, -10.0f, 10.0f)},
      {"rayWindowAbove", in_range(p.ray_window_above, 0.0f, 10.0f)},
      {"rayWindowBelow", in_range(p.ray_window_below, 0.01f, 100.0f)},
      {"rayDirection", p.ray_direction.allFinite() && p.ray_direction.norm() > 1e-6f},
      {"ikTolerance", in_range(p.ik_tolerance, 1e-5f, 0.1f)},
      {"ikIterations", p.ik_iterations >= 1 && p.ik_iterations <= 1000},
      {"ikDeadlockStep", p.ik_deadlock_step > 0.0f && p.ik_deadlock_step <= 6.2831853f},
  };
  for (const Check& ch : checks)
    if (!ch.ok) return Status::error(std::string("adapt: parameter ") + ch.name + " is out of range");
  return Status::success();
}

Status TerrainAdaptJob::run(TerrainAdaptResult& out) const {
  Status s = validate();
  if (!s) return s;
  out = TerrainAdaptResult{};
  FootMap mapped;
  s = map_feet(input->skeleton, feet, mapped);
  if (!s) return s;
  const float unit = figure_metres_per_unit(mapped);
  if (unit != 1.0f) {  // adapted in metres, written back in the figure's units
    Asset scaled;
    scaled.skeleton = input->skeleton;
    scale_skeleton(scaled.skeleton, unit);
    scaled.clips = {input->clips[clip_index]};
    scale_clip(scaled.clips[0], unit);
    Ground g;
    scale_ground(*ground, unit, g);
    TerrainAdaptJob job = *this;
    job.input = &scaled;
    job.clip_index = 0;
    job.ground = &g;
    s = job.run(out);
    if (!s) return s;
    const float inv = 1.0f / unit;
    scale_clip(out.clip, inv);
    out.forward_velocity *= inv;
    for (float& v : out.root_offset) v *= inv;
    for (Vec3& v : out.hip_offset) v *= inv;
    for (auto& leg : out.ankle_target)
      for (Vec3& v : leg) v *= inv;
    mapped.notes = out.analysis.feet.notes;
    mapped.notes.push_back("figure legs are " + std::to_string(mapped.legs[0].length) + " units long: adapted in metres at " +
                           std::to_string(unit) + " m per unit (thresholds and quality figures in metres)");
    out.analysis.feet = mapped;
    out.analysis.floor.offset *= inv;
    out.analysis.floor.lowest_contact *= inv;
    for (float& c : out.analysis.clearance) c *= inv;
    return Status::success();
  }
  const Skeleton& sk = input->skeleton;
  Clip clip = input->clips[clip_index];
  const int n = clip.frame_count;
  const float fps = clip.fps;
  const ProjectOptions project = project_options(params);
  const double t0 = now_ms();

  // In-place cycles walk forward so their feet plant instead of sliding back: at the speed
  // given, or at the speed their supporting foot slides back.
  Vec3 velocity = Vec3(0, 0, params.forward_speed);
  if (params.forward_speed == 0.0f && params.auto_forward) {
    TerrainAnalysis probe;
    s = map_feet(sk, feet, probe.feet);
    if (!s) return s;
    ClipMotion m;
    evaluate_motion(sk, clip, m);
    const int first = first_analysed_frame(m, probe.feet.hip);
    std::vector<std::vector<Vec3>> tracks;
    for (const Leg& leg : probe.feet.legs)
      for (const FootPoint& p : leg.points) tracks.push_back(point_track(m, p));
    std::vector<Vec3> hip_track(n);
    for (int f = 0; f < n; ++f) hip_track[f] = m.position(f, probe.feet.hip);
    velocity = in_place_velocity(tracks, hip_track, first, fps, probe.feet.legs[0].length);
  }
  out.forward_velocity = velocity;
  if (velocity != Vec3::Zero())
    for (int f = 0; f < n; ++f) clip.at(f, 0).translation += velocity * (f / fps);

  // 2, 4. Capture floor, clearances and contacts of the input.
  TerrainAnalysis& an = out.analysis;
  s = analyse_clip(sk, clip, params, feet, tags, an);
  if (!s) return s;
  const FootMap& fm = an.feet;
  ClipMotion motion;
  evaluate_motion(sk, clip, motion);
  out.ms_analysis = static_cast<float>(now_ms() - t0);

  // 3. Root projection.
  const double t1 = now_ms();
  std::vector<Vec3> hip(n);
  for (int f = 0; f < n; ++f) hip[f] = motion.position(f, fm.hip);
  root_offsets(hip, an.floor, *ground, project, params.root_halflife, fps, out.root_offset);
  const Vec3 up = Vec3::UnitY();

  // 5. Ankle targets per leg.
  const int L = static_cast<int>(fm.legs.size());
  std::vector<AnkleTargets> targets(L);
  std::vector<std::vector<Vec3>> ankle_in(L);  // #L x #frames input ankles after the root projection
  AnkleTargetOptions ao;
  ao.blend_in = params.blend_in;
  ao.blend_out = params.blend_out;
  ao.clearance = params.clearance;
  ao.project = project;
  ao.first = an.first_frame;
  ao.toe_limit = ToeBendOptions{}.limit;
  int k0 = 0;
  std::vector<std::vector<uint8_t>> slow(an.down.size());  // #points x #frames: in a slow stretch of the input
  for (int l = 0; l < L; ++l) {
    const Leg& leg = fm.legs[l];
    const int P = static_cast<int>(leg.points.size());
    LegMotion lm;
    lm.ankle_position.resize(n);
    lm.ankle_rotation.resize(n);
    lm.point_offset.assign(P, std::vector<Vec3>(n));
    lm.input_height.assign(P, std::vector<float>(n));
    for (int i = 0; i < P; ++i) {
      lm.down.push_back(an.down[k0 + i]);
      lm.clearance.push_back(an.clearance[k0 + i]);
    }
    lm.bent_toe = bendable_toe(sk, leg);
    for (int i = 0; i < P && lm.bent_toe >= 0; ++i)
      if (leg.points[i].role == FootRole::ball) lm.bent_toe_ball = i;
    lm.slow.assign(n, 0);
    for (int i = 0; i < P; ++i) {
      slow[k0 + i] = slow_frames(motion, leg.points[i], an.first_frame);
      for (int f = 0; f < n; ++f) lm.slow[f] |= slow[k0 + i][f];
    }
    for (int f = 0; f < n; ++f) {
      const Vec3 a = motion.position(f, leg.ankle);
      const Quat q = motion.rotation(f, leg.ankle);
      lm.ankle_position[f] = a + up * out.root_offset[f];
      lm.ankle_rotation[f] = q;
      for (int i = 0; i < P; ++i) {
        const Vec3 p = motion.point(f, leg.points[i]);
        lm.point_offset[i][f] = q.inverse() * (p - a);
        lm.input_height[i][f] = p.y() - an.floor.height(p);
      }
    }
    ankle_targets(lm, *ground, an.floor, ao, targets[l]);
    ankle_in[l] = lm.ankle_position;
    k0 += P;
  }

  // 6, 7. Hip target within the legs' reach; 8a. counter-balancing shifts it further.
  HipReach reach;
  reach.sockets.assign(L, std::vector<Vec3>(n));
  reach.bent.assign(L, std::vector<float>(n));
  reach.halflife = params.hip_halflife;
  reach.fps = fps;
  // The hips' vertical acceleration stays within 1.5 times the input's plus 1 mm/frame^2: half
  // the input's and 1 mm/frame^2 are the drop's budget.
  float accel_in = 0.0f;
  for (int f = an.first_frame + 1; f + 1 < n; ++f) accel_in = std::max(accel_in, std::fabs(hip[f + 1].y() - 2 * hip[f].y() + hip[f - 1].y()));
  reach.max_accel = 0.5f * accel_in + 0.001f;
  for (int l = 0; l < L; ++l) {
    for (int f = 0; f < n; ++f) {
      reach.sockets[l][f] = motion.position(f, fm.legs[l].upper) + up * out.root_offset[f];
      // Each leg may straighten before the hips drop: holding a planted leg to the input's knee
      // bend drops the hips for every centimetre a contact target lies farther than the input's
      // ankle, which bends the other knee more (stairs, where the feet land two treads apart).
      reach.bent[l][f] = fm.legs[l].length;
    }
    reach.targets.push_back(targets[l].position);
    reach.radius.push_back(fm.legs[l].length);
    reach.max_radius.push_back(fm.legs[l].length * params.stretch_max);
  }
  std::vector<std::vector<Vec3>>& sockets = reach.sockets;
  const std::vector<std::vector<Vec3>>& ankle = reach.targets;
  std::vector<Vec3> balance_shift(n, Vec3::Zero());
  hip_offsets(reach, out.hip_offset);
  if (params.balance) {  // then the legs' reach again, from the balanced hips
    BalanceInput bi;
    bi.legs = &fm.legs;
    bi.hip = hip;
    bi.hip_shift = out.hip_offset;
    bi.ankle_input = ankle_in;
    bi.ankle_target = ankle;
    bi.root_offset = out.root_offset;
    bi.gain = params.balance_gain;
    bi.halflife = params.hip_halflife;
    bi.fps = fps;
    balance_offsets(bi, balance_shift);
    for (int l = 0; l < L; ++l)
      for (int f = 0; f < n; ++f) sockets[l][f] += balance_shift[f];
    hip_offsets(reach, out.hip_offset);
  }
  for (int f = 0; f < n; ++f) out.hip_offset[f] += balance_shift[f];
  out.ms_targets = static_cast<float>(now_ms() - t1);
  for (const AnkleTargets& t : targets) {
    out.ankle_target.push_back(t.position);
    out.pivot.push_back(t.pivot);
  }

  // 8b. FABRIK places the ankles; the rest of the body keeps the input pose.
  const double t2 = now_ms();
  std::vector<JointLimits> limits(sk.joint_count());
  FabrikSolver ik;
  ik.skeleton = &sk;
  ik.limits = &limits;
  ik.tolerance = params.ik_tolerance;
  ik.max_iterations = params.ik_iterations;
  ik.deadlock_step = params.ik_deadlock_step;
  std::vector<int> effector_leg;  // FABRIK places the legs whose foot hangs from the knee
  for (const Leg& leg : fm.legs) {
    if (leg.detached) continue;
    effector_leg.push_back(static_cast<int>(&leg - fm.legs.data()));
    IkEffector e;
    e.joint = leg.ankle;
    e.has_orientation = true;
    e.chain_root = leg.upper;
    ik.effectors.push_back(e);
  }
  FabrikContext ctx;
  FabrikResult r;
  std::vector<Transform> local(sk.joint_count());
  std::vector<Mat4> model;
  out.clip = clip;
  for (int f = 0; f < n; ++f) {
    std::copy(clip.local.begin() + static_cast<size_t>(f) * clip.joint_count,
              clip.local.begin() + static_cast<size_t>(f + 1) * clip.joint_count, local.begin());
    local_to_model(sk, local, model);
    translate_model(sk, model, fm.hip, up * out.root_offset[f] + out.hip_offset[f], local);
    for (size_t i = 0; i < effector_leg.size(); ++i) {
      ik.effectors[i].target_model = targets[effector_leg[i]].position[f];
      ik.effectors[i].orientation_model = targets[effector_leg[i]].rotation[f];
    }
    for (int l = 0; l < L; ++l) {
      // Stretch only as far as this frame needs (FABRIK alone would use any length in range).
      const Leg& leg = fm.legs[l];
      const float need = (sockets[l][f] + out.hip_offset[f] - balance_shift[f] - targets[l].position[f]).norm() / leg.length;
      for (int j : {leg.knee, leg.ankle}) {
        limits[j].length_min = 1.0f;
        limits[j].length_max = std::clamp(need * 1.001f, 1.0f, params.stretch_max);
      }
    }
    ik.pose_local = &local;
    if (ik.effectors.empty()) {
      r.local = local;
    } else {
      s = ik.run(r, ctx);
      if (!s) return Status::error("adapt: frame " + std::to_string(f) + ": " + s.message);
    }
    for (int l = 0; l < L; ++l) {
      const Leg& leg = fm.legs[l];
      if (!r.converged && !leg.detached) reach_two_bone(sk, leg, r.local[leg.ankle].translation, targets[l].position[f], r.local, model);  // FABRIK short
      if (leg.detached) place_detached_leg(sk, leg, targets[l].position[f], targets[l].rotation[f], r.local, model);
      else swivel_knee(sk, motion, f, leg, targets[l].rotation[f], r.local, model);
    }
    if (!r.converged) {  // counted after the two-bone finish: an ankle still off its target
      local_to_model(sk, r.local, model);
      for (int l : effector_leg)
        if ((model[fm.legs[l].ankle].block<3, 1>(0, 3) - targets[l].position[f]).norm() > params.ik_tolerance) {
          ++out.ik_unconverged_frames;
          break;
        }
    }
    for (int j = 0; j < sk.joint_count(); ++j) {
      const Transform& t = r.local[j];
      if (!t.translation.allFinite() || !t.rotation.coeffs().allFinite())
        return Status::error("adapt: frame " + std::to_string(f) + ": the IK produced a non-finite pose");
      out.clip.at(f, j) = t;
    }
  }
  // 8c. The toe tips on their own contact heights: the toes bend (the IK fitted heel and ball).
  ToeBendOptions tb;
  tb.blend = std::max(params.blend_in, params.blend_out);
  tb.project = project;
  for (int l = 0, k = 0; l < L; k += static_cast<int>(fm.legs[l].points.size()), ++l) {
    const int toe = bendable_toe(sk, fm.legs[l]);
    if (toe < 0) continue;
    std::vector<uint8_t> planted(n);
    for (int f = 0; f < n; ++f) planted[f] = targets[l].pivot[f] >= 0;
    bend_toe(sk, fm.legs[l], toe, an.down[k + toe], planted, slow[k + toe], an.clearance[k + toe], *ground, an.floor, tb,
             out.clip);
  }
  out.ms_ik = static_cast<float>(now_ms() - t2);

  // Quality figures of the result.
  ClipMotion adapted;
  evaluate_motion(sk, out.clip, adapted);
  MetricsInput mi;
  mi.input = &motion;
  mi.output = &adapted;
  mi.feet = &fm;
  mi.ground = ground;
  mi.floor = an.floor;
  mi.clearance = an.clearance;
  mi.down = an.down;
  mi.first = an.first_frame;
  mi.project = project;
  mi.root_offset = out.root_offset;
  out.metrics = terrain_metrics(mi);
  return Status::success();
}

}  // namespace rigless
