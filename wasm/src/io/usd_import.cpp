// USD import, top level: TinyUSDZ reads the stage (USDA, USDC or USDZ) into prims; the stage is
// walked once for world transforms, then the skeleton, the meshes and the clips are read from it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>

// TinyUSDZ's headers (third party): keep their warnings out of ours.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stage.hh>
#include <tinyusdz.hh>
#include <xform.hh>
#pragma GCC diagnostic pop

#include "units.h"
#include "usd.h"
#include "usd_import_parts.h"

namespace rigless {

Mat4d usd_matrix(const double m[4][4]) {
  Mat4d out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out(r, c) = m[c][r];
  return out;
}

std::string first_line(const std::string& text, const std::string& fallback) {
  size_t begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return fallback;
  size_t end = text.find_first_of("\r\n", begin);
  std::string line = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
  if (line.size() > 300) line = line.substr(0, 300) + "…";
  return line;
}

bool looks_like_usd(const std::vector<uint8_t>& bytes) {
  auto starts = [&](const char* magic) {
    const size_t n = std::strlen(magic);
    return bytes.size() >= n && std::equal(magic, magic + n, bytes.begin());
  };
  if (starts("#usda") || starts("PXR-USDC")) return true;
  // A USDZ package is an uncompressed zip whose first file is the root layer.
  if (!starts("PK\x03\x04") || bytes.size() < 30) return false;
  const size_t name_length = bytes[26] | (bytes[27] << 8);
  if (bytes.size() < 30 + name_length) return false;
  std::string name(bytes.begin() + 30, bytes.begin() + 30 + name_length);
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  auto ends = [&](const char* ext) {
    const size_t n = std::strlen(ext);
    return name.size() >= n && name.compare(name.size() - n, n, ext) == 0;
  };
  return ends(".usda") || ends(".usdc") || ends(".usd");
}

Mat4d world_at(const UsdStageWalk& walk, int index, double t) {
  Mat4d local = Mat4d::Identity();
  const UsdPrim& at = walk.prims[index];
  bool reset = false;
  if (at.xformable) {
    auto m = at.xformable->GetLocalMatrix(t, tinyusdz::value::TimeSampleInterpolationType::Linear, &reset);
    if (m) local = usd_matrix(m.value().m);
  }
  if (reset || at.parent < 0) return local;
  return world_at(walk, at.parent, t) * local;
}

void xform_times(const UsdStageWalk& walk, int index, std::set<double>& times) {
  for (int i = index; i >= 0; i = walk.prims[i].parent) {
    if (!walk.prims[i].xformable) continue;
    for (const tinyusdz::XformOp& op : walk.prims[i].xformable->xformOps) {
      const auto samples = op.get_timesamples();
      if (samples) times.insert(samples->get_times().begin(), samples->get_times().end());
    }
  }
}

namespace {

// Every prim, parents first, with its world transform at the stage's first time code.
void walk_prims(const tinyusdz::Stage& stage, UsdStageWalk& walk) {
  std::function<void(const tinyusdz::Prim&, int, int)> visit = [&](const tinyusdz::Prim& prim, int parent,
                                                                   int skel_root) {
    const int index = static_cast<int>(walk.prims.size());
    if (prim.as<tinyusdz::SkelRoot>()) skel_root = index;
    UsdPrim at{&prim, prim.absolute_path().full_path_name(), Mat4d::Identity(), skel_root, parent, nullptr};
    if (!tinyusdz::CastToXformable(prim, &at.xformable)) at.xformable = nullptr;
    if (at.xformable && at.xformable->has_timesamples()) ++walk.animated_xforms;
    walk.prims.push_back(at);
    walk.prims.back().world = world_at(walk, index, walk.first_time);
    walk.by_path[walk.prims.back().path] = index;
    for (const tinyusdz::Prim& child : prim.children()) visit(child, index, skel_root);
  };
  for (const tinyusdz::Prim& root : stage.root_prims()) visit(root, -1, -1);
}

// Stage units and up axis -> metres, +Y up, with notes saying from what.
Status stage_conversion(const tinyusdz::Stage& stage, const UsdImportOptions& options, UsdStageWalk& walk,
                        Asset& asset) {
  const tinyusdz::StageMetas& metas = stage.metas();
  double meters = metas.metersPerUnit.authored() ? metas.metersPerUnit.get_value() : 0.01;  // UsdGeom's fallback
  if (!(meters > 0) || !std::isfinite(meters))
    return Status::error("USD: metersPerUnit is " + format_number(meters) + ": not a length");
  char line[200];
  if (options.unit_scale > 0.0f) {
    std::snprintf(line, sizeof line, "units: %g m per unit as given (the stage says %g%s)", double(options.unit_scale),
                  meters, metas.metersPerUnit.authored() ? "" : ", USD's fallback: the stage does not say");
    meters = options.unit_scale;
  } else if (!metas.metersPerUnit.authored()) {
    std::snprintf(line, sizeof line,
                  "units: the stage has no metersPerUnit: read as centimetres (USD's fallback 0.01)");
  } else {
    std::snprintf(line, sizeof line, "units: the stage says %g m per unit%s", meters,
                  meters == 1.0 ? "" : ": converted to metres");
  }
  asset.notes.push_back(line);
  asset.unit_scale = static_cast<float>(meters);
  Mat4d axes = Mat4d::Identity();
  const tinyusdz::Axis up = metas.upAxis.get_value();
  if (up == tinyusdz::Axis::Z) {  // (x, y, z) -> (x, z, -y): a -90 degree turn about X
    axes.block<3, 3>(0, 0) << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    asset.notes.push_back("axes: the stage's up is +Z: converted to +Y up, right-handed");
  } else if (up != tinyusdz::Axis::Y) {
    return Status::error("USD: upAxis must be Y or Z");
  }
  walk.to_model = axes;
  walk.to_model.block<3, 3>(0, 0) *= meters;
  // USD's rule: timeCodesPerSecond, else framesPerSecond, else 24. Clips take a frame per
  // framesPerSecond when it is authored (a 48 time code stage at 24 fps: every second code).
  const bool has_fps = metas.framesPerSecond.authored();
  double tcps = metas.timeCodesPerSecond.authored() ? metas.timeCodesPerSecond.get_value()
                : has_fps                           ? metas.framesPerSecond.get_value()
                                                    : 24.0;
  if (!(tcps > 0 && tcps <= 1000)) {
    asset.notes.push_back("the stage's timeCodesPerSecond is not usable: clips at 24 fps");
    tcps = 24;
  }
  walk.time_codes_per_second = walk.frames_per_second = tcps;
  const double fps = metas.framesPerSecond.get_value();
  if (has_fps && fps > 0 && fps <= 1000 && fps != tcps) {
    walk.frames_per_second = fps;
    walk.frame_step = tcps / fps;
    std::snprintf(line, sizeof line, "time: %g time codes per second, clips at the stage's %g frames per second", tcps,
                  fps);
    asset.notes.push_back(line);
  }
  const double start = metas.startTimeCode.get_value();
  walk.first_time = std::isfinite(start) ? start : 0.0;
  return Status::success();
}

}  // namespace

Status import_usd(const std::vector<uint8_t>& bytes, const std::string& file_name, const UsdImportOptions& options,
                  Asset& out) {
  out = Asset{};
  if (options.unit_scale != 0.0f && (!(options.unit_scale > 0.0f) || !std::isfinite(options.unit_scale)))
    return Status::error("unit scale must be a positive number");
  tinyusdz::Stage stage;
  Status s = read_usd_stage(bytes, file_name, options.layers, stage, out);
  if (!s) return s;
  out.source_format = "usd";
  UsdStageWalk walk;
  s = stage_conversion(stage, options, walk, out);
  if (!s) return s;
  walk_prims(stage, walk);
  if (walk.animated_xforms)
    out.notes.push_back(std::to_string(walk.animated_xforms) +
                        " prim transform(s) are animated: followed by the skeleton's clips and point caches; "
                        "other meshes are placed at the stage's first time code");
  UsdSkeletonBinding binding;
  s = import_usd_skeleton(stage, walk, binding, out);
  if (!s) return s;
  std::vector<UsdBlendShapeTokens> shapes;
  s = import_usd_meshes(stage, walk, binding, out, shapes);
  if (!s) return s;
  s = import_usd_clips(stage, walk, binding, shapes, out);
  if (!s) return s;
  if (out.skeleton.joint_count() == 0 && out.meshes.empty()) {
    std::string why;  // a stage made of arcs to layers that were not at hand says which
    for (const std::string& note : out.notes)
      if (note.rfind("composition: not loaded", 0) == 0) why = "; " + note;
    return Status::error("USD: the stage has no Skeleton and no Mesh" + why);
  }
  return Status::success();
}

}  // namespace rigless
