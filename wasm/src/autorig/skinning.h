// Skinned deformation of the rest mesh by a pose of the auto-rig skeleton: linear-blend
// skinning and dual-quaternion skinning (Kavan et al. 2008, which keeps volume at twisting
// joints where the linear blend collapses), and Mesh Deform: per-frame meshes from key poses.
#pragma once
#include <vector>

#include "../core/skeleton.h"
#include "bone_heat.h"

namespace rigless::autorig {

enum class SkinMethod { linear, dual_quaternion };

// skeleton  rest skeleton; local  #J local transforms of a pose; skin  #J (output) model-space
// matrices carrying rest positions to posed ones: model(pose) * inverse(model(rest)).
void skin_matrices(const Skeleton& skeleton, const std::vector<Transform>& local, std::vector<Mat4>& skin);

// rest  #V rest positions; weights  #V; skin  #J from skin_matrices; out  #V posed positions.
// Rigid parts of the skin matrices only (rotation and translation; scale is ignored by the
// dual-quaternion method).
void skin_mesh(const std::vector<Vec3>& rest, const SkinWeights& weights, const std::vector<Mat4>& skin,
               SkinMethod method, std::vector<Vec3>& out);

}  // namespace rigless::autorig
