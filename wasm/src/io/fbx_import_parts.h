// Internal to the FBX importer: what the skeleton, clip and mesh parts share.
#pragma once
#include <ufbx.h>

#include <vector>

#include "../core/asset.h"

namespace rigless {

struct FbxJoints {
  std::vector<int> joint_of_node;       // #scene nodes (by typed_id) skeleton joint, -1 when not a joint
  std::vector<const ufbx_node*> nodes;  // #J the node of each joint
};

Mat4 fbx_matrix(const ufbx_matrix& m);

// The options import_fbx loads with (metres, +Y up, geometry converted, bad indices refused).
ufbx_load_opts fbx_load_options();

// Every mesh node as a Mesh in model space (see fbx.h); `blend_channels` gets, per asset mesh,
// the channel of each of its morph targets, for the clips' weights.
Status import_fbx_meshes(const ufbx_scene& scene, const FbxJoints& joints, Asset& asset,
                         std::vector<std::vector<const ufbx_blend_channel*>>& blend_channels);

}  // namespace rigless
