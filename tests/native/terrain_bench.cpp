// Native twin of the WASM terrain benchmark and a command-line probe of the pipeline:
//   terrain_bench CLIP KIND [MIN_MS] [AHEAD] [CLIP_INDEX]
// KIND: flat, stairs-up, stairs-down, slope-up, slope-down, bumps (laid along the walk, AHEAD
// metres, default 1, in front of the start). Adapts clip CLIP_INDEX (default 0) repeatedly for MIN_MS
// (default 0 = once) and prints one JSON object: frames_per_s and the quality figures; with
// TERRAIN_WORST=1 in the environment also each foot point's worst frame (stderr). KIND
// "capture" is the clip's own fitted floor, where the adaptation should change little.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <cmath>

#include "core/fk.h"
#include "terrain/motion.h"
#include "ground/presets.h"
#include "io/load.h"
#include "terrain/adapt.h"
#include "terrain/placement.h"

using namespace rigless;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: terrain_bench CLIP KIND [MIN_MS] [AHEAD] [CLIP_INDEX]\n");
    return 2;
  }
  const std::string kind = argv[2];
  const double min_ms = argc > 3 ? std::stod(argv[3]) : 0.0;
  const float ahead = argc > 4 ? std::stof(argv[4]) : 1.0f;
  std::ifstream in(argv[1], std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Asset asset;
  Status s = load_asset(bytes, argv[1], LoadOptions{}, asset);
  if (!s || asset.clips.empty()) {
    std::fprintf(stderr, "terrain_bench: %s\n", s ? "no clip" : s.message.c_str());
    return 2;
  }
  TerrainAdaptJob job;
  job.input = &asset;
  job.clip_index = argc > 5 ? std::stoi(argv[5]) : 0;
  if (job.clip_index < 0 || job.clip_index >= static_cast<int>(asset.clips.size())) {
    std::fprintf(stderr, "terrain_bench: no clip %d\n", job.clip_index);
    return 2;
  }
  const Clip& clip = asset.clips[job.clip_index];
  TerrainAnalysis an;
  s = analyse_clip(asset.skeleton, clip, job.params, {}, {}, an);
  if (!s) {
    std::fprintf(stderr, "terrain_bench: %s\n", s.message.c_str());
    return 2;
  }
  std::vector<Vec3> hip;
  for (int f = 0; f < clip.frame_count; ++f) {
    std::vector<Vec3> p;
    model_positions(asset.skeleton, clip, static_cast<float>(f), p);
    hip.push_back(p[an.feet.hip]);
  }
  GroundPreset preset;
  const size_t dash = kind.find('-');
  preset.kind = kind.substr(0, dash);
  const bool down = dash != std::string::npos && kind.substr(dash + 1) == "down";
  if (down) preset.riser = -preset.riser, preset.slope_degrees = -preset.slope_degrees;
  place_preset_along_walk(hip, an.first_frame, an.floor, ahead, preset);
  Mesh mesh;
  Ground ground;
  if (preset.kind == "capture") {  // the clip's own fitted floor: adaptation should change little
    preset.kind = "flat";
    s = make_preset_ground(preset, mesh);
    for (Vec3& v : mesh.positions) v.y() = an.floor.height(v);
  } else {
    s = make_preset_ground(preset, mesh);
  }
  if (s) s = make_ground({mesh}, kind, ground);
  if (!s) {
    std::fprintf(stderr, "terrain_bench: %s\n", s.message.c_str());
    return 2;
  }
  job.ground = &ground;
  TerrainAdaptResult r;
  double frames = 0, elapsed_ms = 0;
  const auto start = std::chrono::steady_clock::now();
  do {
    s = job.run(r);
    if (!s) {
      std::fprintf(stderr, "terrain_bench: %s\n", s.message.c_str());
      return 2;
    }
    frames += r.clip.frame_count;
    elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  } while (elapsed_ms < min_ms);
  const TerrainMetrics& m = r.metrics;
  std::printf(
      "{\"frames_per_s\": %.1f, \"max_sink\": %.5f, \"max_contact_error\": %.5f, \"max_drift\": %.5f, "
      "\"root_accel_input\": %.5f, \"root_accel_output\": %.5f, \"bone_scale_min\": %.4f, \"bone_scale_max\": %.4f, "
      "\"min_knee_agreement\": %.4f, \"ik_unconverged_frames\": %d, \"first_frame\": %d, \"floor\": [%.5f, %.5f, "
      "%.4f], "
      "\"ms\": [%.1f, %.1f, %.1f]}\n",
      frames / (elapsed_ms / 1000.0), m.max_sink, m.max_contact_error, m.max_drift, m.root_accel_input,
      m.root_accel_output, m.bone_scale_min, m.bone_scale_max, m.min_knee_agreement, r.ik_unconverged_frames,
      r.analysis.first_frame, r.analysis.floor.slope_x, r.analysis.floor.slope_z, r.analysis.floor.offset,
      r.ms_analysis, r.ms_targets, r.ms_ik);
  if (std::getenv("TERRAIN_WORST")) {  // the worst frame of each point for sink and contact error
    ClipMotion in_m, out_m;
    evaluate_motion(asset.skeleton, clip, in_m);
    evaluate_motion(asset.skeleton, r.clip, out_m);
    for (int k = 0; k < r.analysis.point_count(); ++k) {
      const FootPoint& pt = r.analysis.point(k);
      float ws = 0, wc = 0;
      int fs = -1, fc = -1;
      for (int f = r.analysis.first_frame; f < out_m.frames; ++f) {
        const Vec3 po = out_m.point(f, pt), pi = in_m.point(f, pt);
        const GroundHit h = project_to_ground(ground, po, ProjectOptions{});
        const float c = r.analysis.clearance[k], ho = po.y() - h.point.y(), hi = pi.y() - r.analysis.floor.height(pi);
        const float sink = std::max(0.0f, c - ho) - std::max(0.0f, c - hi);
        if (sink > ws) ws = sink, fs = f;
        if (r.analysis.down[k][f] && std::fabs(ho - c) > wc) wc = std::fabs(ho - c), fc = f;
      }
      std::fprintf(stderr, "worst %s: sink %.3f at %d, contact %.3f at %d (pivot there %d)\n", pt.name.c_str(), ws, fs,
                   wc, fc, fc >= 0 ? r.pivot[r.analysis.point_leg[k]][fc] : -9);
    }
  }
  for (const std::string& note : r.analysis.feet.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
  for (int k = 0; k < r.analysis.point_count(); ++k) {
    const auto ranges = contact_ranges(r.analysis.down[k]);
    std::fprintf(stderr, "%s clearance %.3f: %zu contacts:", r.analysis.point(k).name.c_str(), r.analysis.clearance[k],
                 ranges.size());
    for (const auto& c : ranges) std::fprintf(stderr, " %d-%d", c.first, c.last);
    std::fprintf(stderr, "\n");
  }
  return 0;
}
