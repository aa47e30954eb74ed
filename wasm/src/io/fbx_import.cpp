// FBX import, top level: ufbx loads the scene converted to metres, +Y up; the skeleton is built
// from the bones and animated nodes, then the meshes, then one clip per animation stack.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "../core/fk.h"
#include "../core/limits.h"
#include "fbx.h"
#include "fbx_import_parts.h"

namespace rigless {

namespace {

std::string text(const ufbx_string& s) { return std::string(s.data, s.length); }

// One line: ufbx's description, plus its detail when it has one.
std::string error_line(const ufbx_error& error) {
  std::string line = text(error.description);
  if (error.info_length > 0) line += ": " + std::string(error.info, error.info_length);
  std::replace(line.begin(), line.end(), '\n', ' ');
  if (error.type == UFBX_ERROR_UNKNOWN) line += " (the file's structure is corrupt or truncated)";
  return "FBX: " + line;
}

Transform transform(const ufbx_transform& t) {
  Transform out;
  out.translation = Vec3(float(t.translation.x), float(t.translation.y), float(t.translation.z));
  out.rotation = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().cast<float>();
  out.scale = Vec3(float(t.scale.x), float(t.scale.y), float(t.scale.z));
  return out;
}

const char* axis_name(ufbx_coordinate_axis a) {
  static const char* names[] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  return a >= 0 && a < 6 ? names[a] : "unknown";
}

bool is_transform_property(const ufbx_string& name) {
  const std::string n = text(name);
  return n == "Lcl Translation" || n == "Lcl Rotation" || n == "Lcl Scaling";
}

// Nodes under the scene root, parents first, in the file's child order.
std::vector<const ufbx_node*> parents_first(const ufbx_scene& scene) {
  std::vector<const ufbx_node*> order, stack;
  const ufbx_node* root = scene.root_node;
  for (size_t i = root->children.count; i-- > 0;) stack.push_back(root->children.data[i]);
  while (!stack.empty()) {
    const ufbx_node* n = stack.back();
    stack.pop_back();
    order.push_back(n);
    for (size_t i = n->children.count; i-- > 0;) stack.push_back(n->children.data[i]);
  }
  return order;
}

Status build_skeleton(const ufbx_scene& scene, FbxJoints& joints, Asset& asset) {
  const size_t n = scene.nodes.count;
  std::vector<bool> wanted(n, false), in_skin(n, false);
  bool any_skin = false;
  for (size_t i = 0; i < scene.skin_clusters.count; ++i)
    if (const ufbx_node* bone = scene.skin_clusters.data[i]->bone_node)
      wanted[bone->typed_id] = in_skin[bone->typed_id] = any_skin = true;
  for (size_t i = 0; i < n; ++i)
    if (scene.nodes.data[i]->bone) wanted[i] = true;
  if (!any_skin)
    for (size_t s = 0; s < scene.anim_stacks.count; ++s)
      for (size_t l = 0; l < scene.anim_stacks.data[s]->layers.count; ++l) {
        const ufbx_anim_layer* layer = scene.anim_stacks.data[s]->layers.data[l];
        for (size_t p = 0; p < layer->anim_props.count; ++p) {
          const ufbx_anim_prop& prop = layer->anim_props.data[p];
          if (prop.element && prop.element->type == UFBX_ELEMENT_NODE && is_transform_property(prop.prop_name))
            wanted[prop.element->typed_id] = true;
        }
      }
  wanted[scene.root_node->typed_id] = false;
  for (size_t i = 0; i < n; ++i)
    if (wanted[i])
      for (const ufbx_node* p = scene.nodes.data[i]->parent; p && !p->is_root && !wanted[p->typed_id]; p = p->parent)
        wanted[p->typed_id] = true;
  Status st = limits::check("skeleton joints", std::count(wanted.begin(), wanted.end(), true), limits::kJoints);
  if (!st) return st;

  Skeleton& sk = asset.skeleton;
  std::set<std::string> taken;
  int unnamed = 0, renamed = 0;
  joints.joint_of_node.assign(n, -1);
  for (const ufbx_node* node : parents_first(scene)) {
    if (!wanted[node->typed_id]) continue;
    std::string name = text(node->name);
    if (name.empty()) name = "node_" + std::to_string(node->typed_id), ++unnamed;
    if (taken.count(name)) name += "_" + std::to_string(node->typed_id), ++renamed;
    while (taken.count(name)) name += "_";
    taken.insert(name);
    joints.joint_of_node[node->typed_id] = sk.joint_count();
    joints.nodes.push_back(node);
    sk.names.push_back(name);
    sk.parents.push_back(node->parent ? joints.joint_of_node[node->parent->typed_id] : -1);
    sk.rest_local.push_back(transform(node->local_transform));
  }
  if (unnamed) asset.notes.push_back(std::to_string(unnamed) + " unnamed joint node(s) named node_<index>");
  if (renamed) asset.notes.push_back(std::to_string(renamed) + " duplicate joint name(s) got a _<node index> suffix");
  std::string ancestors;
  for (int j = 0; j < sk.joint_count(); ++j)
    if (!in_skin[joints.nodes[j]->typed_id] && !joints.nodes[j]->bone)
      ancestors += (ancestors.empty() ? "" : ", ") + sk.names[j];
  if (any_skin && !ancestors.empty())
    asset.notes.push_back("non-bone ancestor node(s) became joints so world transforms stay exact: " + ancestors);
  if (!any_skin && sk.joint_count() > 0)
    asset.notes.push_back("no skin: the skeleton is the bones, the animated nodes and their ancestors");
  return Status::success();
}

// One clip per animation stack, sampled at the scene's frame rate from its start to its stop.
Status import_clips(const ufbx_scene& scene, const FbxJoints& joints,
                    const std::vector<std::vector<const ufbx_blend_channel*>>& blend_channels, Asset& asset) {
  double fps = scene.settings.frames_per_second;
  if (!(fps > 0 && fps <= 1000)) {
    asset.notes.push_back("the file's frame rate is not usable: clips sampled at 30 fps");
    fps = 30;
  }
  const int nj = asset.skeleton.joint_count();
  for (size_t s = 0; s < scene.anim_stacks.count; ++s) {
    const ufbx_anim_stack* stack = scene.anim_stacks.data[s];
    Clip clip;
    clip.name = text(stack->name);
    if (clip.name.empty()) clip.name = "take_" + std::to_string(s);
    clip.fps = static_cast<float>(fps);
    const double span = stack->time_end - stack->time_begin;
    if (!std::isfinite(span) || span < 0)
      return Status::error("animation stack '" + clip.name + "': its time span is not valid");
    const double frames = std::floor(span * fps + 0.5) + 1;
    Status st =
        limits::check("animation stack '" + clip.name + "': frames", uint64_t(std::min(frames, 1e18)), limits::kFrames);
    if (st)
      st = limits::check("animation stack '" + clip.name + "': frames x joints",
                         uint64_t(frames) * uint64_t(std::max(nj, 1)), limits::kClipTransforms);
    if (!st) return st;
    for (size_t m = 0; m < blend_channels.size(); ++m)
      if (!blend_channels[m].empty()) clip.morph_weights.push_back({int(m), int(blend_channels[m].size()), {}});
    clip.resize(static_cast<int>(frames), nj);
    for (int f = 0; f < clip.frame_count; ++f) {
      const double t = stack->time_begin + f / fps;
      for (int j = 0; j < nj; ++j) clip.at(f, j) = transform(ufbx_evaluate_transform(stack->anim, joints.nodes[j], t));
      for (MorphWeights& w : clip.morph_weights)
        for (int k = 0; k < w.target_count; ++k)
          w.weights[size_t(f) * w.target_count + k] =
              float(ufbx_evaluate_blend_weight(stack->anim, blend_channels[w.mesh][k], t));
    }
    asset.clips.push_back(std::move(clip));
  }
  return Status::success();
}

// What ufbx converted, and what the file's header said.
void conversion_notes(const ufbx_scene& scene, float unit_scale, Asset& asset) {
  const ufbx_scene_settings& st = scene.settings;
  char line[256];
  if (unit_scale > 0.0f)
    std::snprintf(line, sizeof line, "units: %g m per unit as given (the file says %g, UnitScaleFactor %g)",
                  double(unit_scale), double(st.original_unit_meters), double(st.original_unit_meters) * 100.0);
  else
    std::snprintf(line, sizeof line, "units: the file says %g m per unit (UnitScaleFactor %g): converted to metres",
                  double(st.original_unit_meters), double(st.original_unit_meters) * 100.0);
  asset.notes.push_back(line);
  std::snprintf(line, sizeof line, "axes: the file's up is %s, front %s: converted to +Y up, right-handed",
                axis_name(st.axes.up), axis_name(st.axes.front));
  asset.notes.push_back(line);
  for (size_t i = 0; i < scene.metadata.warnings.count; ++i) {
    const ufbx_warning& w = scene.metadata.warnings.data[i];
    std::string note = "FBX reader: " + text(w.description);
    if (w.count > 1) note += " (" + std::to_string(w.count) + " times)";
    asset.notes.push_back(note);
  }
  float height = 0;
  if (!asset.meshes.empty()) {
    float lo = INFINITY, hi = -INFINITY;
    for (const Mesh& m : asset.meshes)
      for (const Vec3& p : m.positions) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
    if (hi > lo) height = hi - lo;
  } else if (asset.skeleton.joint_count() > 0) {
    height = rest_height(asset.skeleton);
  }
  if (unit_scale == 0.0f && (height > 3.0f || (height > 0 && height < 0.05f))) {
    std::snprintf(
        line, sizeof line,
        "figure is %.3g m tall after the unit conversion: the file's UnitScaleFactor may be wrong (give a unit "
        "scale, metres per file unit, to override it)",
        double(height));
    asset.notes.push_back(line);
  }
}

}  // namespace

Mat4 fbx_matrix(const ufbx_matrix& m) {
  Mat4 out = Mat4::Identity();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) out(r, c) = float(m.cols[c].v[r]);
  return out;
}

ufbx_load_opts fbx_load_options() {
  ufbx_load_opts opts = {};
  opts.file_format = UFBX_FILE_FORMAT_FBX;
  opts.target_axes = ufbx_axes_right_handed_y_up;
  opts.target_unit_meters = 1.0;
  opts.space_conversion = UFBX_SPACE_CONVERSION_MODIFY_GEOMETRY;
  opts.geometry_transform_handling = UFBX_GEOMETRY_TRANSFORM_HANDLING_MODIFY_GEOMETRY;
  opts.inherit_mode_handling = UFBX_INHERIT_MODE_HANDLING_COMPENSATE;
  opts.index_error_handling = UFBX_INDEX_ERROR_HANDLING_NO_INDEX;  // the mesh import refuses or drops, per attribute
  opts.load_external_files = false;
  opts.ignore_embedded = true;  // textures are not needed
  opts.temp_allocator.memory_limit = opts.result_allocator.memory_limit = 1024ull * 1024 * 1024;
  return opts;
}

Status import_fbx(const std::vector<uint8_t>& bytes, const FbxImportOptions& options, Asset& out) {
  out = Asset{};
  if (options.unit_scale != 0.0f && (!(options.unit_scale > 0.0f) || !std::isfinite(options.unit_scale)))
    return Status::error("unit scale must be a positive number");
  ufbx_load_opts opts = fbx_load_options();
  ufbx_error error;
  if (options.unit_scale > 0.0f) {
    // ufbx scales by (file's metres per unit) / target_unit_meters: read the file's unit first.
    ufbx_load_opts header = opts;
    header.ignore_all_content = true;
    ufbx_scene* settings = ufbx_load_memory(bytes.data(), bytes.size(), &header, &error);
    if (!settings) return Status::error(error_line(error));
    opts.target_unit_meters = settings->settings.original_unit_meters / options.unit_scale;
    ufbx_free_scene(settings);
  }
  ufbx_scene* scene = ufbx_load_memory(bytes.data(), bytes.size(), &opts, &error);
  if (!scene) return Status::error(error_line(error));
  struct Free {
    ufbx_scene* s;
    ~Free() { ufbx_free_scene(s); }
  } free_scene{scene};

  // An ASCII file cut between two sections parses; without its Connections section nothing is
  // linked (no skin, no animation), so that is refused like any other truncation.
  static const char kConnections[] = "Connections:";
  if (scene->metadata.ascii && std::search(bytes.begin(), bytes.end(), kConnections, kConnections + 12) == bytes.end())
    return Status::error("FBX: the ASCII file has no Connections section (truncated?)");
  out.source_format = "fbx";
  out.unit_scale =
      options.unit_scale > 0.0f ? options.unit_scale : static_cast<float>(scene->settings.original_unit_meters);
  FbxJoints joints;
  Status s = build_skeleton(*scene, joints, out);
  if (!s) return s;
  std::vector<std::vector<const ufbx_blend_channel*>> blend_channels;
  s = import_fbx_meshes(*scene, joints, out, blend_channels);
  if (!s) return s;
  s = import_clips(*scene, joints, blend_channels, out);
  if (!s) return s;
  conversion_notes(*scene, options.unit_scale, out);
  return Status::success();
}

}  // namespace rigless
