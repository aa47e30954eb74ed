// BVH import: a recursive-descent parser of the HIERARCHY, then one motion line per frame.
#include "bvh.h"

#include <cctype>
#include <cmath>
#include <unordered_map>

#include "../core/fk.h"
#include "../core/limits.h"
#include "text_scan.h"
#include "units.h"

namespace rigless {
namespace {

// kScale: an Xscale, Yscale or Zscale column (some exporters write them). Skipping it loses
// nothing while its value is 1, which the motion reader checks on every frame.
enum Channel { kXpos, kYpos, kZpos, kXrot, kYrot, kZrot, kScale };

bool scale_channel(std::string_view token) {
  std::string lower(token);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower == "xscale" || lower == "yscale" || lower == "zscale";
}

bool channel_from_name(std::string_view token, Channel& out) {
  static const char* const kNames[] = {"xposition", "yposition", "zposition", "xrotation", "yrotation", "zrotation"};
  std::string lower(token);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (int i = 0; i < 6; ++i)
    if (lower == kNames[i]) return out = static_cast<Channel>(i), true;
  return false;
}

struct BvhJoint {
  std::string name;  // empty for an End Site until named after its parent
  int parent = -1;
  int line = 0;  // where it was declared
  bool has_offset = false;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // file units
  std::vector<Channel> channels;
};

constexpr int kMaxDepth = 256;  // deeper nesting is corrupt input, and would exhaust the stack

class HierarchyParser {
 public:
  explicit HierarchyParser(TextScanner& scanner) : s_(scanner) {}

  // "joint 'Hips' Xscale" for every scale channel.
  std::vector<std::string> scales;

  // Reads HIERARCHY and every ROOT up to MOTION.
  Status run(std::vector<BvhJoint>& joints) {
    std::string_view tok;
    if (!s_.next_token_any_line(tok)) return Status::error("file is empty");
    if (tok != "HIERARCHY") return error("expected HIERARCHY, found " + quoted(tok));
    for (;;) {
      if (!s_.next_token_any_line(tok))
        return joints_.empty() ? error("file ends before any ROOT") : error("file ends before MOTION");
      if (tok == "MOTION") break;
      if (tok != "ROOT") return error("expected ROOT or MOTION, found " + quoted(tok));
      Status st = joint(-1, 0, false);
      if (!st) return st;
    }
    if (joints_.empty()) return error("MOTION before any ROOT: the file has no skeleton");
    joints = std::move(joints_);
    return Status::success();
  }

 private:
  Status error(const std::string& message) const { return Status::error(s_.where() + ": " + message); }

  // After ROOT / JOINT / "End": the name (rest of the line), '{', then the body up to '}'.
  Status joint(int parent, int depth, bool end_site) {
    if (depth > kMaxDepth) return error("joints nested deeper than " + std::to_string(kMaxDepth));
    BvhJoint j;
    j.parent = parent;
    j.line = s_.line();
    std::string name(s_.rest_of_line());
    bool brace = false;
    if (!name.empty() && name.back() == '{') {  // "JOINT Hips {" on one line
      name.pop_back();
      while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.pop_back();
      brace = true;
    }
    if (end_site) {
      if (name != "Site") return error("expected 'End Site', found 'End " + name + "'");
    } else {
      if (name.empty()) return error("joint without a name");
      j.name = utf8_name(name);
    }
    const std::string what = end_site ? "End Site of '" + joints_[parent].name + "'" : "joint '" + name + "'";
    std::string_view tok;
    if (!brace) {
      if (!s_.next_token_any_line(tok)) return error("file ends after " + what + ": missing '{'");
      if (tok != "{") return error("expected '{' after " + what + ", found " + quoted(tok));
    }
    const int index = static_cast<int>(joints_.size());
    if (Status st = limits::check("joints", joints_.size() + 1, limits::kJoints); !st) return error(st.message);
    joints_.push_back(std::move(j));
    for (;;) {
      if (!s_.next_token_any_line(tok)) return error("file ends inside " + what + ": missing '}'");
      if (tok == "}") break;
      Status st;
      if (tok == "OFFSET") {
        st = offset(index, what);
      } else if (tok == "CHANNELS") {
        st = channels(index, what);
      } else if (tok == "JOINT") {
        st = joint(index, depth + 1, false);
      } else if (tok == "End") {
        st = joint(index, depth + 1, true);
      } else if (tok == "MOTION" || tok == "ROOT") {
        return error(std::string(tok) + " inside " + what + ": missing '}'");
      } else {
        return error("unexpected " + quoted(tok) + " in " + what);
      }
      if (!st) return st;
    }
    if (!joints_[index].has_offset)
      return Status::error("line " + std::to_string(joints_[index].line) + ": " + what + " has no OFFSET");
    return Status::success();
  }

  Status offset(int index, const std::string& what) {
    BvhJoint& j = joints_[index];
    if (j.has_offset) return error(what + " has two OFFSETs");
    for (int k = 0; k < 3; ++k) {
      std::string_view tok;
      if (!s_.next_token_any_line(tok)) return error("file ends inside the OFFSET of " + what);
      if (!parse_finite(tok, j.offset[k]))
        return error("OFFSET of " + what + ": " + quoted(tok) + " is not a finite number");
    }
    j.has_offset = true;
    return Status::success();
  }

  Status channels(int index, const std::string& what) {
    BvhJoint& j = joints_[index];
    if (!j.channels.empty()) return error(what + " has two CHANNELS lines");
    std::string_view tok;
    double count = 0;
    if (!s_.next_token_any_line(tok) || !parse_finite(tok, count) || count < 0 || count > 12 ||
        count != std::floor(count))
      return error("CHANNELS of " + what + " needs a count from 0 to 12");
    for (int k = 0; k < static_cast<int>(count); ++k) {
      Channel c = kScale;
      if (!s_.next_token_any_line(tok)) return error("file ends inside the CHANNELS of " + what);
      if (!channel_from_name(tok, c)) {
        if (!scale_channel(tok))
          return error("CHANNELS of " + what + ": unknown channel " + quoted(tok) +
                       " (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)");
        scales.push_back(what + " " + std::string(tok));
      }
      for (Channel seen : j.channels)
        if (seen == c && c != kScale) return error("CHANNELS of " + what + " lists " + quoted(tok) + " twice");
      j.channels.push_back(c);
    }
    return Status::success();
  }

  TextScanner& s_;
  std::vector<BvhJoint> joints_;
};

// Names End Sites "<parent>_end" (with a number if a real joint already has that name) and
// refuses duplicate joint names.
Status name_joints(std::vector<BvhJoint>& joints) {
  std::unordered_map<std::string, int> line_of;
  for (const BvhJoint& j : joints) {
    if (j.name.empty()) continue;
    auto [it, fresh] = line_of.emplace(j.name, j.line);
    if (!fresh)
      return Status::error("line " + std::to_string(j.line) + ": joint name '" + j.name +
                           "' is used twice (first at line " + std::to_string(it->second) + ")");
  }
  for (BvhJoint& j : joints) {
    if (!j.name.empty()) continue;
    const std::string base = joints[j.parent].name + "_end";
    std::string name = base;
    for (int k = 2; line_of.count(name); ++k) name = base + std::to_string(k);
    line_of.emplace(name, j.line);
    j.name = name;
  }
  return Status::success();
}

// Reads "Frames: N" and "Frame Time: t" (the colon may stand apart).
Status motion_header(TextScanner& s, int& frames, double& frame_time) {
  std::string_view tok;
  auto err = [&](const std::string& m) { return Status::error(s.where() + ": " + m); };
  auto colon = [&](std::string_view word, std::string_view& value) {
    if (tok == std::string(word) + ":") return s.next_token_any_line(value);
    if (tok != word) return false;
    if (!s.next_token_any_line(value)) return false;
    if (value == ":") return s.next_token_any_line(value);
    return value.size() > 1 && value[0] == ':' ? (value.remove_prefix(1), true) : false;
  };
  std::string_view value;
  if (!s.next_token_any_line(tok)) return err("file ends after MOTION: missing 'Frames:'");
  double n = 0;
  if (!colon("Frames", value)) return err("expected 'Frames: <count>' after MOTION, found " + quoted(tok));
  if (!parse_finite(value, n) || n < 0 || n != std::floor(n) || n > 1e18)
    return err("Frames: " + quoted(value) + " is not a frame count");
  if (Status st = limits::check("Frames", static_cast<uint64_t>(n), limits::kFrames); !st) return err(st.message);
  frames = static_cast<int>(n);
  if (!s.next_token_any_line(tok) || tok != "Frame" || !s.next_token_any_line(tok) || !colon("Time", value))
    return err("expected 'Frame Time: <seconds>' after Frames");
  if (!parse_finite(value, frame_time) || !(frame_time >= 1e-6))  // below a microsecond fps overflows
    return err("Frame Time: " + quoted(value) + " is not a positive number of seconds");
  if (s.next_token(tok)) return err("unexpected " + quoted(tok) + " after Frame Time");
  return Status::success();
}

// 1/frame_time, snapped to a whole number when the file's rounding of the frame time is all that
// separates them (".0083333" is 120 fps).
float fps_from_frame_time(double frame_time) {
  const double fps = 1.0 / frame_time;
  const double whole = std::round(fps);
  return static_cast<float>(whole >= 1.0 && std::fabs(fps - whole) < 2e-4 * fps ? whole : fps);
}

// Chooses metres per file unit and says why in a note.
Status choose_unit_scale(const Skeleton& skeleton_file_units, float given, float& scale, std::string& note) {
  if (given != 0.0f) {
    if (!(given > 0.0f) || !std::isfinite(given)) return Status::error("unit scale must be a positive number");
    scale = given;
    note = "units: " + format_number(given, 6) + " m/unit as given";
    return Status::success();
  }
  std::vector<Mat4> model;
  local_to_model(skeleton_file_units, skeleton_file_units.rest_local, model);
  Eigen::Vector3f lo = model[0].block<3, 1>(0, 3), hi = lo;
  for (const Mat4& m : model) {
    lo = lo.cwiseMin(m.block<3, 1>(0, 3));
    hi = hi.cwiseMax(m.block<3, 1>(0, 3));
  }
  const Eigen::Vector3f extent = hi - lo;
  int axis = 1;
  float size = extent.y();
  std::string measure = "figure height ";
  if (extent.y() < 0.5f * extent.maxCoeff()) {  // lying down or Z-up: the height would mislead
    size = extent.maxCoeff(&axis);
    measure = std::string("figure size (largest extent, along ") + "XYZ"[axis] + ") ";
  }
  if (!(size > 0.0f)) {
    scale = 1.0f;
    note = "units: metres assumed (the rest pose has no extent to measure)";
    return Status::success();
  }
  const LengthUnit unit = guess_length_unit(size);
  scale = unit.metres_per_unit;
  note = "units: " + describe(unit) + " detected from " + measure + format_number(size);
  return Status::success();
}

}  // namespace

Status import_bvh(const std::string& text, const BvhImportOptions& options, Asset& out) {
  TextScanner s(text);
  std::vector<BvhJoint> joints;
  HierarchyParser hierarchy(s);
  Status st = hierarchy.run(joints);
  if (!st) return st;
  st = name_joints(joints);
  if (!st) return st;

  Skeleton skeleton;
  int value_count = 0;
  for (const BvhJoint& j : joints) {
    skeleton.names.push_back(j.name);
    skeleton.parents.push_back(j.parent);
    Transform t;
    t.translation = j.offset.cast<float>();
    skeleton.rest_local.push_back(t);
    value_count += static_cast<int>(j.channels.size());
  }
  float scale = 1.0f;
  std::string unit_note;
  st = choose_unit_scale(skeleton, options.unit_scale, scale, unit_note);
  if (!st) return st;
  for (size_t i = 0; i < joints.size(); ++i)
    skeleton.rest_local[i].translation = (joints[i].offset * scale).cast<float>();

  int frames = 0;
  double frame_time = 0;
  st = motion_header(s, frames, frame_time);
  if (!st) return st;
  st = limits::check("frames x joints", uint64_t(frames) * joints.size(), limits::kClipTransforms);
  if (!st) return Status::error(s.where() + ": " + st.message);

  Clip clip;
  clip.name = "motion";
  clip.fps = fps_from_frame_time(frame_time);
  clip.joint_count = skeleton.joint_count();
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  std::vector<double> values(value_count);
  int frame = 0, trailing_line = 0;
  if (value_count == 0) {  // no channels: the motion lines are empty, every frame is the rest pose
    frame = frames;
    for (int f = 0; f < frames; ++f)
      clip.local.insert(clip.local.end(), skeleton.rest_local.begin(), skeleton.rest_local.end());
  }
  while (value_count > 0 && s.next_line()) {
    std::string_view tok;
    int n = 0;
    if (frame == frames && s.next_token(tok)) {  // after the announced frames: numbers are more frames, text is junk
      double x;
      if (!parse_finite(tok, x)) {
        trailing_line = s.line();
        break;
      }
      ++n;
    }
    while (s.next_token(tok)) {
      if (n < value_count && !parse_finite(tok, values[n]))
        return Status::error(s.where() + ": frame " + std::to_string(frame) + ", value " + std::to_string(n + 1) +
                             ": " + quoted(tok) + " is not a finite number");
      ++n;
    }
    if (n == 0) continue;  // blank line (trailing newlines)
    if (frame == frames)
      return Status::error(s.where() + ": more motion lines than 'Frames: " + std::to_string(frames) + "' says");
    if (n != value_count)
      return Status::error(s.where() + ": frame " + std::to_string(frame) + " has " + std::to_string(n) +
                           " values, the channels need " + std::to_string(value_count));
    int v = 0;
    for (const BvhJoint& j : joints) {
      Eigen::Vector3d position = j.offset;
      Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
      for (Channel c : j.channels) {
        const double x = values[v++];
        if (c == kScale) {
          if (std::abs(x - 1.0) > 1e-6)
            return Status::error(s.where() + ": frame " + std::to_string(frame) + ": joint '" + j.name +
                                 "' is scaled by " + format_number(x) +
                                 " (scale channels other than 1 are not supported)");
          continue;
        }
        if (c <= kZpos) position[c] += x;
        else rotation = rotation * Eigen::Quaterniond(Eigen::AngleAxisd(x * M_PI / 180.0, axes[c - kXrot]));
      }
      Transform t;
      t.translation = (position * scale).cast<float>();
      t.rotation = rotation.normalized().cast<float>();
      clip.local.push_back(t);
    }
    ++frame;
  }
  if (frame < frames)
    return Status::error(s.where() + ": file ends after " + std::to_string(frame) + " of the " +
                         std::to_string(frames) + " frames that 'Frames:' announces (truncated?)");
  clip.frame_count = frames;

  out.source_format = "bvh";
  out.skeleton = std::move(skeleton);
  out.unit_scale = scale;
  out.notes.push_back(unit_note);
  out.notes.push_back("axes: BVH is Y-up and right-handed like glTF, so axes are kept as in the file");
  if (!hierarchy.scales.empty()) {
    std::string list;
    for (const std::string& c : hierarchy.scales) list += (list.empty() ? "" : ", ") + c;
    out.notes.push_back("scale channels skipped (1 on every frame): " + list);
  }
  if (trailing_line)
    out.notes.push_back("text after the " + std::to_string(frames) + " frames ignored (from line " +
                        std::to_string(trailing_line) + ")");
  if (frames == 0) out.notes.push_back("the file has no frames: only the skeleton is imported");
  else out.clips.push_back(std::move(clip));
  return Status::success();
}

}  // namespace rigless
