#include "adapt.h"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../core/fk.h"
#include "../ground/ground_frame.h"
#include "adapt_stages.h"
#include "figure_units.h"
#include "motion.h"
#include "root_projection.h"

namespace rigless {
namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <typename T>
bool in_range(T v, T lo, T hi) {
  return v >= lo && v <= hi;  // false for NaN
}

// The name of the first parameter outside its range in the table (params.h), or nullptr.
const char* out_of_range(const TerrainParams& p) {
#define RIGLESS_RANGE_number(name, member, lo, hi) \
  if (!in_range(p.member, lo, hi)) return name;
#define RIGLESS_RANGE_integer RIGLESS_RANGE_number
#define RIGLESS_RANGE_boolean(name, member, lo, hi)
#define RIGLESS_RANGE_option(name, member, lo, hi)
#define RIGLESS_RANGE(kind, name, member, lo, hi, unit) RIGLESS_RANGE_##kind(name, member, lo, hi)
  RIGLESS_TERRAIN_PARAMS(RIGLESS_RANGE)
#undef RIGLESS_RANGE
#undef RIGLESS_RANGE_option
#undef RIGLESS_RANGE_boolean
#undef RIGLESS_RANGE_integer
#undef RIGLESS_RANGE_number
  // Each component is in [-1, 1]; the direction must not vanish.
  if (!(p.ray_direction.norm() > 1e-6f)) return "rayDirection";
  return nullptr;
}

// Contacts farther than this from the file's floor hint at an offset root.
constexpr float kFloorWarnDistance = 0.03f;

std::string centimetres(float metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f cm", metres * 100.0f);
  return buf;
}

// More than a tenth of the frames with no ground under the root: the ground is elsewhere, or
// Z-up, or in other units than the clip, and the result there only holds the last height.
std::string ground_miss_warning(const std::vector<int>& missed, int frames) {
  std::string runs;
  size_t i = 0;
  for (int shown = 0; i < missed.size() && shown < 4; ++shown) {
    size_t e = i;
    while (e + 1 < missed.size() && missed[e + 1] == missed[e] + 1) ++e;
    runs += (runs.empty() ? "" : ", ") + std::to_string(missed[i]) + (e > i ? "-" + std::to_string(missed[e]) : "");
    i = e + 1;
  }
  return "warning: the ground lies under the root on " + std::to_string(frames - static_cast<int>(missed.size())) +
         " of " + std::to_string(frames) + " frames (none on frames " + runs + (i < missed.size() ? ", ..." : "") +
         "): there the result holds the last ground height; check the ground's position, up axis and units";
}

std::string floor_note(const CaptureFloor& floor) {
  const char* level = floor.level == FloorLevel::file       ? "the file's floor (y = 0)"
                      : floor.level == FloorLevel::contacts ? "the lowest foot contact"
                                                            : "the given height";
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "capture floor: level from %s at %.3f m, tilt %.2f%% along x and %.2f%% along z about x %.2f, z %.2f",
                level, floor.offset, floor.slope_x * 100.0f, floor.slope_z * 100.0f, floor.pivot_x, floor.pivot_z);
  return buf;
}

}  // namespace

Status analyse_clip(const Skeleton& sk, const Clip& clip, const TerrainParams& params,
                    const std::vector<FootSpec>& feet, const std::vector<ContactTag>& tags, TerrainAnalysis& out) {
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
    out.floor.pivot_x /= unit;
    out.floor.pivot_z /= unit;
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
    out.feet.notes.push_back(
        "warning: the feet's lowest contacts sit " + centimetres(out.floor.lowest_contact) +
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
  if (const char* name = out_of_range(params))
    return Status::error(std::string("adapt: parameter ") + name + " is out of range");
  return Status::success();
}

Status analyse_walk(const Skeleton& sk, const Clip& clip, const TerrainParams& params,
                    const std::vector<FootSpec>& feet, const std::vector<ContactTag>& tags, Clip& walked,
                    Vec3& velocity, TerrainAnalysis& out) {
  walked = clip;
  const Status s = walk_in_place_cycle(sk, feet, params, walked, velocity);
  return s ? analyse_clip(sk, walked, params, feet, tags, out) : s;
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
    mapped.notes.push_back("figure legs are " + std::to_string(mapped.legs[0].length) +
                           " units long: adapted in metres at " + std::to_string(unit) +
                           " m per unit (thresholds and quality figures in metres)");
    out.analysis.feet = mapped;
    out.analysis.floor.offset *= inv;
    out.analysis.floor.pivot_x *= inv;
    out.analysis.floor.pivot_z *= inv;
    out.analysis.floor.lowest_contact *= inv;
    for (float& c : out.analysis.clearance) c *= inv;
    return Status::success();
  }
  const Skeleton& sk = input->skeleton;
  Clip clip;
  const double t0 = now_ms();
  TerrainAnalysis& an = out.analysis;
  s = analyse_walk(sk, input->clips[clip_index], params, feet, tags, clip, out.forward_velocity, an);
  if (!s) return s;
  ClipMotion motion;
  evaluate_motion(sk, clip, motion);
  out.ms_analysis = static_cast<float>(now_ms() - t0);

  const double t1 = now_ms();
  std::vector<Vec3> hip(motion.frames);
  for (int f = 0; f < motion.frames; ++f) hip[f] = motion.position(f, an.feet.hip);
  const std::vector<int> missed =
      root_offsets(hip, an.floor, *ground, project_options(params), params.root_halflife, clip.fps, out.root_offset);
  const int analysed = motion.frames - an.first_frame;
  if (missed.size() * 10 > static_cast<size_t>(std::max(analysed, 1)))
    an.feet.notes.push_back(ground_miss_warning(missed, motion.frames));
  for (std::string& w :
       ground_frame_warnings(guess_ground_frame(*ground, an.feet.legs.empty() ? 0.0f : an.feet.legs[0].length)))
    an.feet.notes.push_back(std::move(w));
  LegTargets legs;
  leg_targets(sk, an, motion, out.root_offset, *ground, params, legs);
  HipTargets hips;
  hip_targets(an, motion, out.root_offset, legs, params, clip.fps, hips);
  out.hip_offset = hips.offset;
  for (const AnkleTargets& t : legs.targets) {
    out.ankle_target.push_back(t.position);
    out.pivot.push_back(t.pivot);
  }
  out.ms_targets = static_cast<float>(now_ms() - t1);

  const double t2 = now_ms();
  s = solve_legs(sk, an.feet, motion, clip, out.root_offset, legs, hips, params, out.clip, out.ik_unconverged_frames);
  if (!s) return s;
  bend_toes(sk, an, legs, *ground, params, out.clip);
  out.ms_ik = static_cast<float>(now_ms() - t2);
  out.metrics = measure_adaptation(sk, an, motion, out.clip, *ground, params, out.root_offset);
  return Status::success();
}

}  // namespace rigless
