// Forward kinematics: local joint transforms to model-space (root's parent = identity) matrices.
#pragma once
#include <vector>

#include "clip.h"
#include "skeleton.h"

namespace rigless {

// local: #J local transforms; out_model: #J model-space matrices (parents-first order).
void local_to_model(const Skeleton& skeleton, const std::vector<Transform>& local, std::vector<Mat4>& out_model);
// The same over arrays: local #joints transforms, parents #joints (parents first), out_model #joints.
void local_to_model(const Transform* local, const int* parents, int joints, Mat4* out_model);

// Convenience: model-space joint positions of one (fractional) frame of a clip.
void model_positions(const Skeleton& skeleton, const Clip& clip, float frame, std::vector<Vec3>& out_positions);

// The rotation of a model matrix, its columns normalised (scale and stretch dropped).
Quat rotation_of(const Mat4& model);

// Gives joint j the model rotation `want` through its local rotation, under its parent's model
// rotation as it is in `model` (#J model matrices of `local`; not recomputed).
void set_model_rotation(const Skeleton& skeleton, const std::vector<Mat4>& model, int joint, const Quat& want,
                        std::vector<Transform>& local);

// Height of the figure in the rest pose: max minus min of the joint positions along Y.
float rest_height(const Skeleton& skeleton);

}  // namespace rigless
