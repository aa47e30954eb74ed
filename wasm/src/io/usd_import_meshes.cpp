// Every Mesh prim of the stage as a Mesh in model space: triangulated faces, vertex normals and
// UVs, the skin (jointIndices / jointWeights, geomBindTransform) for meshes bound to the imported
// skeleton, blend shapes as morph targets, and time-sampled points as a point cache.
#include <algorithm>
#include <cmath>
#include <set>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <stage.hh>
#include <usdGeom.hh>
#include <usdSkel.hh>
#pragma GCC diagnostic pop

#include "../core/limits.h"
#include "obj_triangulate.h"
#include "skin_weights.h"
#include "usd_import_parts.h"

namespace rigless {

namespace {

using tinyusdz::GeomMesh;
using tinyusdz::GeomPrimvar;
using tinyusdz::Interpolation;
namespace value = tinyusdz::value;

const std::string* relationship_target(const tinyusdz::Relationship& rel, std::string& storage) {
  if (rel.is_path()) storage = rel.targetPath.full_path_name();
  else if (rel.is_pathvector() && !rel.targetPathVector.empty()) storage = rel.targetPathVector[0].full_path_name();
  else return nullptr;
  return &storage;
}

// The skeleton a mesh is bound to: its own skel:skeleton, else its SkelRoot's.
std::string bound_skeleton(const UsdStageWalk& walk, const UsdPrim& at, const GeomMesh& mesh) {
  std::string path;
  if (mesh.skeleton && relationship_target(*mesh.skeleton, path)) return path;
  if (at.skel_root >= 0)
    if (const auto* root = walk.prims[at.skel_root].prim->as<tinyusdz::SkelRoot>())
      if (root->skeleton && relationship_target(*root->skeleton, path)) return path;
  return "";
}

template <typename T>
bool read_primvar(const GeomMesh& mesh, const std::string& name, std::vector<T>& out, Interpolation& interpolation,
                  uint32_t& element_size) {
  GeomPrimvar pv;
  if (!mesh.get_primvar(name, &pv)) return false;
  interpolation = pv.get_interpolation();
  element_size = pv.get_elementSize();
  return pv.flatten_with_indices(&out);
}

bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

Vec3 apply(const Mat4d& m, const value::point3f& p) {
  return (m.block<3, 3>(0, 0) * Eigen::Vector3d(p.x, p.y, p.z) + m.block<3, 1>(0, 3)).cast<float>();
}

struct MeshReader {
  const tinyusdz::Stage& stage;
  const UsdStageWalk& walk;
  const UsdSkeletonBinding& binding;
  Asset& asset;
  std::vector<UsdBlendShapeTokens>& shapes;
  MeshImportNotes counts;
  int faceVarying_normals = 0, faceVarying_uvs = 0, small_faces = 0, left_handed = 0, other_skeleton = 0;
  int point_caches = 0;

  Status read(const UsdPrim& at, const GeomMesh& mesh);
  Status skin(const UsdPrim& at, const GeomMesh& mesh, Mesh& out);
  Status blend_shapes(const UsdPrim& at, const GeomMesh& mesh, const Mat4d& to_model, Mesh& out);
  Status point_cache(const UsdPrim& at, const tinyusdz::Animatable<std::vector<value::point3f>>& points,
                     const Mat4d& to_model, Mesh& out);
};

Status MeshReader::read(const UsdPrim& at, const GeomMesh& mesh) {
  const std::string where = "Mesh " + at.path;
  Mesh out;
  out.name = mesh.get_name().empty() ? at.prim->element_name() : mesh.get_name();
  const std::string skeleton = bound_skeleton(walk, at, mesh);
  GeomPrimvar probe;
  const bool has_skin = mesh.get_primvar("skel:jointIndices", &probe);
  const bool to_ours = binding.prim >= 0 && skeleton == walk.prims[binding.prim].path;
  if (has_skin && !to_ours && !skeleton.empty() && binding.prim >= 0) {
    ++other_skeleton;
    return Status::success();
  }
  const bool skinned = has_skin && binding.prim >= 0 && (to_ours || skeleton.empty());

  // Mesh space -> model space: through the skeleton's bind (geomBindTransform) when skinned.
  Mat4d to_model = walk.to_model * at.world;
  if (skinned) {
    Mat4d geom_bind = Mat4d::Identity();
    GeomPrimvar pv;
    value::matrix4d m;
    if (mesh.get_primvar("skel:geomBindTransform", &pv) && pv.get_value(&m)) geom_bind = usd_matrix(m.m);
    to_model = binding.skel_to_model * geom_bind;
  }

  // Points: the default value, or the first time sample of a point cache.
  const auto points_attr = mesh.points.get_value();
  if (!points_attr) return Status::error("USD: " + where + " has no points");
  std::vector<value::point3f> points;
  const bool cached = points_attr->is_timesamples();
  if (cached) {
    const auto& samples = points_attr->get_timesamples().get_samples();
    points = samples.front().value;
  } else if (!points_attr->get_scalar(&points)) {
    return Status::error("USD: " + where + ": its points are not readable");
  }
  Status st = limits::check(where + ": points", points.size(), limits::kVertices);
  if (!st) return st;
  for (const value::point3f& p : points) {
    out.positions.push_back(apply(to_model, p));
    if (!finite(out.positions.back()))
      return Status::error("USD: " + where + ": point " + std::to_string(out.positions.size() - 1) + " is not finite");
  }

  // Faces, fanned or ear-clipped; a left-handed mesh's winding is reversed.
  const std::vector<int32_t> counts_ = mesh.get_faceVertexCounts();
  const std::vector<int32_t> indices = mesh.get_faceVertexIndices();
  const bool flip = mesh.orientation.get_value() == tinyusdz::Orientation::LeftHanded;
  if (flip) ++left_handed;
  size_t cursor = 0;
  std::vector<uint32_t> polygon;
  for (size_t f = 0; f < counts_.size(); ++f) {
    const int n = counts_[f];
    if (n < 0 || cursor + size_t(n) > indices.size())
      return Status::error("USD: " + where + ": face " + std::to_string(f) + " runs past faceVertexIndices (" +
                           std::to_string(indices.size()) + " indices)");
    polygon.clear();
    for (int k = 0; k < n; ++k) {
      const int32_t v = indices[cursor + k];
      if (v < 0 || size_t(v) >= points.size())
        return Status::error("USD: " + where + ": face " + std::to_string(f) + " uses point " + std::to_string(v) +
                             " but the mesh has " + std::to_string(points.size()));
      polygon.push_back(uint32_t(v));
    }
    cursor += size_t(n);
    if (n < 3) {
      ++small_faces;
      continue;
    }
    if (flip) std::reverse(polygon.begin(), polygon.end());
    triangulate_polygon(out.positions, polygon, out.triangles);
  }
  st = limits::check(where + ": triangles", out.triangles.size(), limits::kTriangles);
  if (!st) return st;

  // Vertex normals (faceVarying ones would split vertices: dropped), turned as the points.
  const std::vector<value::normal3f> normals = mesh.get_normals();
  const Interpolation ni = mesh.get_normalsInterpolation();
  if (!normals.empty() && !cached) {
    if ((ni == Interpolation::Vertex || ni == Interpolation::Varying) && normals.size() == points.size()) {
      const Eigen::Matrix3d n_model = to_model.block<3, 3>(0, 0).inverse().transpose();
      for (const value::normal3f& n : normals)
        out.normals.push_back((n_model * Eigen::Vector3d(n.x, n.y, n.z)).normalized().cast<float>());
      if (flip)
        for (Vec3& n : out.normals) n = -n;
    } else {
      ++faceVarying_normals;
    }
  }
  // UVs (primvars:st), USD's origin bottom-left -> ours top-left.
  std::vector<value::texcoord2f> st2;
  std::vector<value::float2> f2;
  Interpolation ui = Interpolation::Vertex;
  uint32_t element = 1;
  if (read_primvar(mesh, "st", st2, ui, element))
    for (const auto& t : st2) f2.push_back({t.s, t.t});
  else read_primvar(mesh, "st", f2, ui, element);
  if (!f2.empty()) {
    if ((ui == Interpolation::Vertex || ui == Interpolation::Varying) && f2.size() == points.size())
      for (const auto& t : f2) out.uvs.emplace_back(t[0], 1.0f - t[1]);
    else ++faceVarying_uvs;
  }

  if (skinned) {
    st = skin(at, mesh, out);
    if (!st) return st;
  }
  st = blend_shapes(at, mesh, to_model, out);
  if (!st) return st;
  if (cached) {
    st = point_cache(at, *points_attr, to_model, out);
    if (!st) return st;
  }
  asset.meshes.push_back(std::move(out));
  return Status::success();
}

// skel:jointIndices / jointWeights (vertex or constant, any element size) -> four influences.
Status MeshReader::skin(const UsdPrim& at, const GeomMesh& mesh, Mesh& out) {
  const std::string where = "Mesh " + at.path;
  std::vector<int> indices;
  std::vector<float> weights;
  Interpolation ii = Interpolation::Vertex, wi = Interpolation::Vertex;
  uint32_t is = 1, ws = 1;
  if (!read_primvar(mesh, "skel:jointIndices", indices, ii, is) ||
      !read_primvar(mesh, "skel:jointWeights", weights, wi, ws))
    return Status::error("USD: " + where + ": skel:jointIndices or skel:jointWeights is missing or not readable");
  const size_t V = out.positions.size();
  const size_t k = std::max<uint32_t>(is, 1);
  if (ws != is || indices.size() != weights.size())
    return Status::error("USD: " + where + ": skel:jointIndices and skel:jointWeights differ in size");
  const bool constant = ii == Interpolation::Constant;
  if (indices.size() != (constant ? k : V * k))
    return Status::error("USD: " + where + ": skel:jointIndices has " + std::to_string(indices.size()) +
                         " values for " + std::to_string(V) + " points of " + std::to_string(k) + " influences");
  // skel:joints reorders the skeleton's joints for this mesh.
  const std::vector<value::token> mesh_joints = mesh.get_joints();
  std::vector<int> joint_of;
  for (const value::token& t : mesh_joints) {
    auto found = binding.joint_of_token.find(t.str());
    if (found == binding.joint_of_token.end())
      return Status::error("USD: " + where + ": skel:joints names '" + t.str() + "', which the skeleton does not have");
    joint_of.push_back(found->second);
  }
  const int J = asset.skeleton.joint_count();
  const int limit = joint_of.empty() ? J : static_cast<int>(joint_of.size());
  std::vector<std::pair<float, int>> influences;
  for (size_t v = 0; v < V; ++v) {
    influences.clear();
    const size_t base = constant ? 0 : v * k;
    for (size_t e = 0; e < k; ++e) {
      const int j = indices[base + e];
      const float w = weights[base + e];
      if (j < 0 || j >= limit)
        return Status::error("USD: " + where + ": point " + std::to_string(v) + " uses joint " + std::to_string(j) +
                             " of " + std::to_string(limit));
      if (!std::isfinite(w))
        return Status::error("USD: " + where + ": point " + std::to_string(v) + " has a weight that is not finite");
      if (w > 0) influences.push_back({w, joint_of.empty() ? j : joint_of[j]});
    }
    std::array<uint16_t, 4> js;
    std::array<float, 4> wt;
    bool had_more = false;
    if (!strongest_four(influences, js, wt, had_more)) {
      js = {0, 0, 0, 0}, wt = {1, 0, 0, 0};
      ++counts.zero_weights;
    }
    if (had_more) ++counts.extra_influences;
    out.skin_joints.push_back(js);
    out.skin_weights.push_back(wt);
  }
  for (const Mat4d& b : binding.bind_model) out.inverse_bind.push_back(b.inverse().cast<float>());
  return Status::success();
}

// skel:blendShapes and their BlendShape targets -> morph targets (offsets turned as the points).
Status MeshReader::blend_shapes(const UsdPrim& at, const GeomMesh& mesh, const Mat4d& to_model, Mesh& out) {
  std::vector<value::token> tokens;
  if (!mesh.blendShapes.get_value(&tokens) || tokens.empty()) return Status::success();
  const std::string where = "Mesh " + at.path;
  std::vector<std::string> targets;
  if (mesh.blendShapeTargets && mesh.blendShapeTargets->is_path())
    targets.push_back(mesh.blendShapeTargets->targetPath.full_path_name());
  else if (mesh.blendShapeTargets && mesh.blendShapeTargets->is_pathvector())
    for (const auto& p : mesh.blendShapeTargets->targetPathVector) targets.push_back(p.full_path_name());
  if (targets.size() != tokens.size())
    return Status::error("USD: " + where + ": skel:blendShapeTargets names " + std::to_string(targets.size()) +
                         " BlendShape(s) for " + std::to_string(tokens.size()) + " skel:blendShapes token(s)");
  const Eigen::Matrix3d linear = to_model.block<3, 3>(0, 0);
  UsdBlendShapeTokens entry;
  entry.mesh = static_cast<int>(asset.meshes.size());
  for (size_t i = 0; i < tokens.size(); ++i) {
    auto found = walk.by_path.find(targets[i]);
    const tinyusdz::BlendShape* shape =
        found == walk.by_path.end() ? nullptr : walk.prims[found->second].prim->as<tinyusdz::BlendShape>();
    if (!shape) return Status::error("USD: " + where + ": blend shape target " + targets[i] + " is not a BlendShape");
    std::vector<value::vector3f> offsets;
    std::vector<int> point_indices;
    shape->offsets.get_value(&offsets);
    const bool sparse = shape->pointIndices.get_value(&point_indices) && !point_indices.empty();
    if (sparse ? point_indices.size() != offsets.size() : offsets.size() != out.positions.size())
      return Status::error("USD: BlendShape " + targets[i] + ": " + std::to_string(offsets.size()) + " offsets for " +
                           std::to_string(sparse ? point_indices.size() : out.positions.size()) +
                           (sparse ? " point indices" : " points"));
    MorphTarget target;
    target.name = tokens[i].str();
    target.position_deltas.assign(out.positions.size(), Vec3::Zero());
    for (size_t k = 0; k < offsets.size(); ++k) {
      const size_t v = sparse ? size_t(point_indices[k]) : k;
      if (sparse && (point_indices[k] < 0 || v >= out.positions.size()))
        return Status::error("USD: BlendShape " + targets[i] + ": point index " + std::to_string(point_indices[k]) +
                             " outside the mesh's " + std::to_string(out.positions.size()) + " points");
      target.position_deltas[v] = (linear * Eigen::Vector3d(offsets[k].x, offsets[k].y, offsets[k].z)).cast<float>();
    }
    out.morph_targets.push_back(std::move(target));
    entry.tokens.push_back(tokens[i].str());
  }
  shapes.push_back(std::move(entry));
  return Status::success();
}

// Time-sampled points: one morph target per time code after the first, and a clip that shows
// each in turn (weight 1 on its frame's target), at the stage's time codes per second.
Status MeshReader::point_cache(const UsdPrim& at, const tinyusdz::Animatable<std::vector<value::point3f>>& points,
                               const Mat4d& to_model, Mesh& out) {
  const std::string where = "Mesh " + at.path;
  if (!out.morph_targets.empty())
    return Status::error("USD: " + where + " has both blend shapes and time-sampled points");
  const auto& samples = points.get_timesamples().get_samples();
  const double first = samples.front().t, last = samples.back().t, step = walk.frame_step;
  const double frames = std::floor((last - first) / step + 0.5) + 1;
  Status st = limits::check(where + ": point cache frames", uint64_t(std::min(frames, 1e18)), limits::kFrames);
  if (st)
    st = limits::check(where + ": point cache frames x points", uint64_t(frames) * out.positions.size(),
                       limits::kClipTransforms * 4);
  if (!st) return st;
  const int F = static_cast<int>(frames);
  bool between = false;
  for (const auto& s : samples) {
    const double k = (s.t - first) / step;
    if (std::fabs(k - std::round(k)) > 1e-9) between = true;
  }
  if (between) asset.notes.push_back(where + ": time samples between frames: sampled at each frame");
  // A mesh that moves as well: each frame's points through its transform at that time.
  std::set<double> moves;
  const int index = int(&at - walk.prims.data());
  xform_times(walk, index, moves);
  if (!moves.empty()) {
    const Mat4d at_first = walk.to_model * world_at(walk, index, first);
    const std::vector<value::point3f>& p0 = samples.front().value;
    for (size_t v = 0; v < p0.size() && v < out.positions.size(); ++v) out.positions[v] = apply(at_first, p0[v]);
  }
  std::vector<value::point3f> p;
  for (int f = 1; f < F; ++f) {
    const double t = first + f * step;
    const Mat4d to_model_t = moves.empty() ? to_model : walk.to_model * world_at(walk, index, t);
    if (!sample_at(points, t, p))
      return Status::error("USD: " + where + ": points at time code " + format_time(t) + " are not readable");
    if (p.size() != out.positions.size())
      return Status::error("USD: " + where + ": points at time code " + format_time(t) + " number " +
                           std::to_string(p.size()) + ", the first sample " + std::to_string(out.positions.size()) +
                           " (a point cache keeps its topology)");
    MorphTarget target;
    target.name = "frame_" + format_time(t);
    target.position_deltas.resize(p.size());
    for (size_t v = 0; v < p.size(); ++v) {
      const Vec3 q = apply(to_model_t, p[v]);
      if (!finite(q))
        return Status::error("USD: " + where + ": point " + std::to_string(v) + " at time code " + format_time(t) +
                             " is not finite");
      target.position_deltas[v] = q - out.positions[v];
    }
    out.morph_targets.push_back(std::move(target));
  }
  Clip clip;
  clip.name = out.name;
  clip.fps = static_cast<float>(walk.frames_per_second);
  MorphWeights weights{static_cast<int>(asset.meshes.size()), F - 1, {}};
  clip.morph_weights.push_back(weights);
  clip.resize(F, asset.skeleton.joint_count());
  for (int f = 0; f < F; ++f)
    for (int j = 0; j < clip.joint_count; ++j) clip.at(f, j) = asset.skeleton.rest_local[j];
  for (int f = 1; f < F; ++f) clip.morph_weights[0].weights[size_t(f) * (F - 1) + (f - 1)] = 1.0f;
  asset.clips.push_back(std::move(clip));
  asset.notes.push_back(where + ": point cache of " + std::to_string(F) + " frames from time code " +
                        format_time(first) + " (clip '" + out.name +
                        "': frame 0 is the first sample, each later frame a morph target)");
  ++point_caches;
  return Status::success();
}

}  // namespace

std::string format_time(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", t);
  return buf;
}

Status import_usd_meshes(const tinyusdz::Stage& stage, const UsdStageWalk& walk, const UsdSkeletonBinding& binding,
                         Asset& asset, std::vector<UsdBlendShapeTokens>& shapes) {
  MeshReader reader{stage, walk, binding, asset, shapes, {}};
  int other_gprims = 0;
  for (const UsdPrim& at : walk.prims) {
    if (const GeomMesh* mesh = at.prim->as<GeomMesh>()) {
      Status st = reader.read(at, *mesh);
      if (!st) return st;
    } else if (at.prim->is<tinyusdz::GeomCube>() || at.prim->is<tinyusdz::GeomSphere>() ||
               at.prim->is<tinyusdz::GeomCylinder>() || at.prim->is<tinyusdz::GeomCone>() ||
               at.prim->is<tinyusdz::GeomCapsule>() || at.prim->is<tinyusdz::GeomPoints>() ||
               at.prim->is<tinyusdz::GeomBasisCurves>()) {
      ++other_gprims;
    }
  }
  append_mesh_notes(reader.counts, asset.notes);
  auto note = [&](int n, const std::string& what) {
    if (n) asset.notes.push_back(std::to_string(n) + " " + what);
  };
  note(other_gprims, "non-mesh geometry prim(s) (cubes, spheres, curves, points…) skipped: meshes are triangles");
  note(reader.faceVarying_normals, "mesh(es) with face-varying or mismatched normals: normals dropped");
  note(reader.faceVarying_uvs, "mesh(es) with face-varying or mismatched UVs (primvars:st): UVs dropped");
  note(reader.small_faces, "face(s) of fewer than 3 points skipped");
  note(reader.left_handed, "left-handed mesh(es): winding reversed to right-handed");
  note(reader.other_skeleton, "mesh(es) bound to another Skeleton skipped");
  return Status::success();
}

}  // namespace rigless
