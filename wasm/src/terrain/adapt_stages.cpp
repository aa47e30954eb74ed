#include "adapt_stages.h"

#include <algorithm>
#include <cmath>

#include "../core/fk.h"
#include "../ik/fabrik_solver.h"
#include "balance.h"
#include "detached_leg.h"
#include "hip_target.h"
#include "in_place.h"
#include "leg_bend.h"
#include "toe_bend.h"

namespace rigless {
namespace {

const Vec3 kUp = Vec3::UnitY();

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

// The input leg of one leg as the ankle-target stage reads it (after the root projection).
LegMotion leg_motion(const Skeleton& sk, const TerrainAnalysis& an, const ClipMotion& motion,
                     const std::vector<float>& root_offset, int l, int k0, std::vector<std::vector<uint8_t>>& slow) {
  const Leg& leg = an.feet.legs[l];
  const int n = motion.frames, P = static_cast<int>(leg.points.size());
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
    lm.point_slow.push_back(slow[k0 + i]);
  }
  for (int f = 0; f < n; ++f) {
    const Vec3 a = motion.position(f, leg.ankle);
    const Quat q = motion.rotation(f, leg.ankle);
    lm.ankle_position[f] = a + kUp * root_offset[f];
    lm.ankle_rotation[f] = q;
    for (int i = 0; i < P; ++i) {
      const Vec3 p = motion.point(f, leg.points[i]);
      lm.point_offset[i][f] = q.inverse() * (p - a);
      lm.input_height[i][f] = p.y() - an.floor.height(p);
    }
  }
  return lm;
}

// The hip-reach problem of hip_offsets from the targets and the input after the root projection.
HipReach hip_reach(const TerrainAnalysis& an, const ClipMotion& motion, const std::vector<float>& root_offset,
                   const LegTargets& legs, const TerrainParams& params, float fps) {
  const FootMap& fm = an.feet;
  const int n = motion.frames, L = static_cast<int>(fm.legs.size());
  HipReach reach;
  reach.sockets.assign(L, std::vector<Vec3>(n));
  reach.bent.assign(L, std::vector<float>(n));
  reach.halflife = params.hip_halflife;
  reach.fps = fps;
  float accel_in = 0.0f;
  for (int f = an.first_frame + 1; f + 1 < n; ++f)
    accel_in = std::max(accel_in, std::fabs(motion.position(f + 1, fm.hip).y() - 2 * motion.position(f, fm.hip).y() +
                                            motion.position(f - 1, fm.hip).y()));
  reach.max_accel = 0.5f * accel_in + 0.001f;
  for (int l = 0; l < L; ++l) {
    for (int f = 0; f < n; ++f) {
      reach.sockets[l][f] = motion.position(f, fm.legs[l].upper) + kUp * root_offset[f];
      // Each leg may straighten before the hips drop: holding a planted leg to the input's knee
      // bend drops the hips for every centimetre a contact target lies farther than the input's
      // ankle, which bends the other knee more (stairs, where the feet land two treads apart).
      reach.bent[l][f] = fm.legs[l].length;
    }
    reach.targets.push_back(legs.targets[l].position);
    reach.radius.push_back(fm.legs[l].length);
    reach.max_radius.push_back(fm.legs[l].length * params.stretch_max);
  }
  return reach;
}

// One FABRIK effector per leg whose foot hangs from the knee; effector_leg[i] is its leg.
FabrikSolver leg_solver(const Skeleton& sk, const FootMap& fm, const TerrainParams& params,
                        std::vector<JointLimits>& limits, std::vector<int>& effector_leg) {
  FabrikSolver ik;
  ik.skeleton = &sk;
  ik.limits = &limits;
  ik.tolerance = params.ik_tolerance;
  ik.max_iterations = params.ik_iterations;
  ik.deadlock_step = params.ik_deadlock_step;
  for (const Leg& leg : fm.legs) {
    if (leg.detached) continue;
    effector_leg.push_back(static_cast<int>(&leg - fm.legs.data()));
    IkEffector e;
    e.joint = leg.ankle;
    e.has_orientation = true;
    e.chain_root = leg.upper;
    ik.effectors.push_back(e);
  }
  return ik;
}

}  // namespace

ProjectOptions project_options(const TerrainParams& p) {
  ProjectOptions o;
  o.direction = p.ray_direction;
  o.window_above = p.ray_window_above;
  o.window_below = p.ray_window_below;
  return o;
}

Status walk_in_place_cycle(const Skeleton& sk, const std::vector<FootSpec>& feet, const TerrainParams& params,
                           Clip& clip, Vec3& velocity) {
  const int n = clip.frame_count;
  velocity = Vec3(0, 0, params.forward_speed);
  if (params.forward_speed == 0.0f && params.auto_forward) {
    FootMap fm;
    const Status s = map_feet(sk, feet, fm);
    if (!s) return s;
    ClipMotion m;
    evaluate_motion(sk, clip, m);
    const int first = first_analysed_frame(m, fm.hip);
    std::vector<std::vector<Vec3>> tracks;
    for (const Leg& leg : fm.legs)
      for (const FootPoint& p : leg.points) tracks.push_back(point_track(m, p));
    std::vector<Vec3> hip_track(n);
    for (int f = 0; f < n; ++f) hip_track[f] = m.position(f, fm.hip);
    velocity = in_place_velocity(tracks, hip_track, first, clip.fps, fm.legs[0].length);
  }
  if (velocity != Vec3::Zero())
    for (int f = 0; f < n; ++f) clip.at(f, 0).translation += velocity * (f / clip.fps);
  return Status::success();
}

void leg_targets(const Skeleton& sk, const TerrainAnalysis& an, const ClipMotion& motion,
                 const std::vector<float>& root_offset, const Ground& ground, const TerrainParams& params,
                 LegTargets& out) {
  const int L = static_cast<int>(an.feet.legs.size());
  out.targets.assign(L, AnkleTargets{});
  out.ankle_input.assign(L, {});
  out.slow.assign(an.down.size(), {});
  AnkleTargetOptions ao;
  ao.blend_in = params.blend_in;
  ao.blend_out = params.blend_out;
  ao.clearance = params.clearance;
  ao.project = project_options(params);
  ao.first = an.first_frame;
  ao.toe_limit = ToeBendOptions{}.limit;
  for (int l = 0, k0 = 0; l < L; k0 += static_cast<int>(an.feet.legs[l].points.size()), ++l) {
    LegMotion lm = leg_motion(sk, an, motion, root_offset, l, k0, out.slow);
    ankle_targets(lm, ground, an.floor, ao, out.targets[l]);
    out.ankle_input[l] = std::move(lm.ankle_position);
  }
}

void hip_targets(const TerrainAnalysis& an, const ClipMotion& motion, const std::vector<float>& root_offset,
                 const LegTargets& legs, const TerrainParams& params, float fps, HipTargets& out) {
  const int n = motion.frames, L = static_cast<int>(an.feet.legs.size());
  HipReach reach = hip_reach(an, motion, root_offset, legs, params, fps);
  out.balance_shift.assign(n, Vec3::Zero());
  hip_offsets(reach, out.offset);
  if (params.balance) {  // then the legs' reach again, from the balanced hips
    BalanceInput bi;
    bi.legs = &an.feet.legs;
    bi.hip.resize(n);
    for (int f = 0; f < n; ++f) bi.hip[f] = motion.position(f, an.feet.hip);
    bi.hip_shift = out.offset;
    bi.ankle_input = legs.ankle_input;
    bi.ankle_target = reach.targets;
    bi.root_offset = root_offset;
    bi.gain = params.balance_gain;
    bi.halflife = params.hip_halflife;
    bi.fps = fps;
    balance_offsets(bi, out.balance_shift);
    for (int l = 0; l < L; ++l)
      for (int f = 0; f < n; ++f) reach.sockets[l][f] += out.balance_shift[f];
    hip_offsets(reach, out.offset);
  }
  for (int f = 0; f < n; ++f) out.offset[f] += out.balance_shift[f];
}

Status solve_legs(const Skeleton& sk, const FootMap& fm, const ClipMotion& motion, const Clip& clip,
                  const std::vector<float>& root_offset, const LegTargets& legs, const HipTargets& hips,
                  const TerrainParams& params, Clip& out, int& unconverged) {
  const int n = clip.frame_count, L = static_cast<int>(fm.legs.size());
  std::vector<JointLimits> limits(sk.joint_count());
  std::vector<int> effector_leg;
  FabrikSolver ik = leg_solver(sk, fm, params, limits, effector_leg);
  FabrikContext ctx;
  FabrikResult r;
  std::vector<Transform> local(sk.joint_count());
  std::vector<Mat4> model;
  out = clip;
  unconverged = 0;
  for (int f = 0; f < n; ++f) {
    std::copy(clip.local.begin() + static_cast<size_t>(f) * clip.joint_count,
              clip.local.begin() + static_cast<size_t>(f + 1) * clip.joint_count, local.begin());
    local_to_model(sk, local, model);
    translate_model(sk, model, fm.hip, kUp * root_offset[f] + hips.offset[f], local);
    for (size_t i = 0; i < effector_leg.size(); ++i) {
      ik.effectors[i].target_model = legs.targets[effector_leg[i]].position[f];
      ik.effectors[i].orientation_model = legs.targets[effector_leg[i]].rotation[f];
    }
    for (int l = 0; l < L; ++l) {
      // Stretch only as far as this frame needs (FABRIK alone would use any length in range).
      const Leg& leg = fm.legs[l];
      const Vec3 socket = motion.position(f, leg.upper) + kUp * root_offset[f] + hips.offset[f];
      const float need = (socket - legs.targets[l].position[f]).norm() / leg.length;
      for (int j : {leg.knee, leg.ankle}) {
        limits[j].length_min = 1.0f;
        limits[j].length_max = std::clamp(need * 1.001f, 1.0f, params.stretch_max);
      }
    }
    ik.pose_local = &local;
    if (ik.effectors.empty()) {
      r.local = local;
    } else {
      const Status s = ik.run(r, ctx);
      if (!s) return Status::error("adapt: frame " + std::to_string(f) + ": " + s.message);
    }
    for (int l = 0; l < L; ++l) {
      const Leg& leg = fm.legs[l];
      const AnkleTargets& t = legs.targets[l];
      if (!r.converged && !leg.detached)
        reach_two_bone(sk, leg, r.local[leg.ankle].translation, t.position[f], r.local, model);
      if (leg.detached) place_detached_leg(sk, leg, t.position[f], t.rotation[f], r.local, model);
      else swivel_knee(sk, motion, f, leg, t.rotation[f], r.local, model);
    }
    if (!r.converged) {  // counted after the two-bone finish: an ankle still off its target
      local_to_model(sk, r.local, model);
      for (int l : effector_leg)
        if ((model[fm.legs[l].ankle].block<3, 1>(0, 3) - legs.targets[l].position[f]).norm() > params.ik_tolerance) {
          ++unconverged;
          break;
        }
    }
    for (int j = 0; j < sk.joint_count(); ++j) {
      const Transform& t = r.local[j];
      if (!t.translation.allFinite() || !t.rotation.coeffs().allFinite())
        return Status::error("adapt: frame " + std::to_string(f) + ": the IK produced a non-finite pose");
      out.at(f, j) = t;
    }
  }
  return Status::success();
}

void bend_toes(const Skeleton& sk, const TerrainAnalysis& an, const LegTargets& legs, const Ground& ground,
               const TerrainParams& params, Clip& clip) {
  const FootMap& fm = an.feet;
  const int n = clip.frame_count;
  ToeBendOptions tb;
  tb.blend = std::max(params.blend_in, params.blend_out);
  tb.project = project_options(params);
  for (int l = 0, k = 0; l < static_cast<int>(fm.legs.size()); k += static_cast<int>(fm.legs[l].points.size()), ++l) {
    const int toe = bendable_toe(sk, fm.legs[l]);
    if (toe < 0) continue;
    std::vector<uint8_t> planted(n);
    for (int f = 0; f < n; ++f) planted[f] = legs.targets[l].pivot[f] >= 0;
    bend_toe(sk, fm.legs[l], toe, an.down[k + toe], planted, legs.slow[k + toe], an.clearance[k + toe], ground,
             an.floor, tb, clip);
  }
}

TerrainMetrics measure_adaptation(const Skeleton& sk, const TerrainAnalysis& an, const ClipMotion& input,
                                  const Clip& adapted, const Ground& ground, const TerrainParams& params,
                                  const std::vector<float>& root_offset) {
  ClipMotion output;
  evaluate_motion(sk, adapted, output);
  MetricsInput mi;
  mi.input = &input;
  mi.output = &output;
  mi.feet = &an.feet;
  mi.ground = &ground;
  mi.floor = an.floor;
  mi.clearance = an.clearance;
  mi.down = an.down;
  mi.first = an.first_frame;
  mi.project = project_options(params);
  mi.root_offset = root_offset;
  return terrain_metrics(mi);
}

}  // namespace rigless
