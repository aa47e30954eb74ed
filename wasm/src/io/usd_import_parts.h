// Internal to the USD importer: the stage walked once (prims with their world transforms) and
// what the skeleton, clip and mesh parts share.
#pragma once
#include <Eigen/Dense>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "../core/asset.h"
#include "mesh_import_notes.h"

// TinyUSDZ (third party): its warnings are not ours.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <stage.hh>
#pragma GCC diagnostic pop

namespace rigless {

using Mat4d = Eigen::Matrix4d;

struct UsdPrim {
  const tinyusdz::Prim* prim;
  std::string path;       // "/Root/Skeleton"
  Mat4d world;            // prim to world, stage units and axes, column vectors
  int skel_root = -1;     // index of the nearest SkelRoot ancestor (or itself) in UsdStageWalk::prims
  int parent = -1;        // index of the parent prim, -1 for a root prim
  const tinyusdz::Xformable* xformable = nullptr;  // its transform ops, when it has them
};

struct UsdStageWalk {
  std::vector<UsdPrim> prims;            // every prim, parents first
  std::map<std::string, int> by_path;    // path -> index in prims
  Mat4d to_model = Mat4d::Identity();    // stage units and axes -> metres, +Y up (rotation and scale)
  double time_codes_per_second = 24;
  double frames_per_second = 24;         // the clips' rate: framesPerSecond when authored, else the above
  double frame_step = 1;                 // time codes per clip frame
  double first_time = 0;                 // the stage's startTimeCode (still xforms are read there)
  int animated_xforms = 0;               // prims whose transform is time-sampled
};

// Prim `index` to world at time code t (stage units and axes).
Mat4d world_at(const UsdStageWalk& walk, int index, double t);
// The time codes at which prim `index` or an ancestor has transform samples.
void xform_times(const UsdStageWalk& walk, int index, std::set<double>& times);

// The skeleton as imported: its joint tokens, and how its space maps into the asset's model space.
struct UsdSkeletonBinding {
  int prim = -1;                          // index in UsdStageWalk::prims, -1 when none
  std::vector<std::string> joint_tokens;  // #J "Hips/Spine"
  std::map<std::string, int> joint_of_token;
  Mat4d skel_to_model = Mat4d::Identity();  // G: skeleton space -> model (a rotation, uniform scale, translation)
  double scale = 1;                         // G's uniform scale
  std::vector<Mat4d> bind_model;            // #J joint bind transforms in model space, unit scale folded out
};

// A mesh's morph targets that the clips animate: blend-shape tokens of the mesh, in target order.
struct UsdBlendShapeTokens {
  int mesh = -1;
  std::vector<std::string> tokens;
};

// An animatable value at time t: the sample at t as it is when there is one (TinyUSDZ 0.9.4's
// linear lookup at a sample's own time can return the sample before it for rotations), else
// interpolated linearly; the default value when it is not time-sampled.
template <typename T>
bool sample_at(const tinyusdz::Animatable<T>& a, double t, T& out) {
  if (a.is_timesamples() && a.get_timesamples().has_sample_at(t))
    return a.get(t, &out, tinyusdz::value::TimeSampleInterpolationType::Held);
  return a.get(t, &out, tinyusdz::value::TimeSampleInterpolationType::Linear);
}

// Row-vector USD matrix (translation in the last row) -> column-vector Mat4d.
Mat4d usd_matrix(const double m[4][4]);

// A time code as printed in notes and errors ("1001", "12.5").
std::string format_time(double t);

// The first line of a TinyUSDZ message, or `fallback` when it is empty.
std::string first_line(const std::string& text, const std::string& fallback);

// The stage of `bytes` with its composition arcs resolved from a .usdz package's files and `layers`
// (loose layers by file name); the arcs no layer provides are skipped with a note.
Status read_usd_stage(const std::vector<uint8_t>& bytes, const std::string& file_name,
                      const std::map<std::string, std::vector<uint8_t>>& layers, tinyusdz::Stage& stage, Asset& asset);
Status import_usd_skeleton(const tinyusdz::Stage& stage, const UsdStageWalk& walk, UsdSkeletonBinding& binding,
                           Asset& asset);
Status import_usd_meshes(const tinyusdz::Stage& stage, const UsdStageWalk& walk, const UsdSkeletonBinding& binding,
                         Asset& asset, std::vector<UsdBlendShapeTokens>& shapes);
Status import_usd_clips(const tinyusdz::Stage& stage, const UsdStageWalk& walk, const UsdSkeletonBinding& binding,
                        const std::vector<UsdBlendShapeTokens>& shapes, Asset& asset);

}  // namespace rigless
