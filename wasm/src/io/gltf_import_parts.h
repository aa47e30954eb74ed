// Internal to the glTF importer: the node graph facts that skeleton, clip and mesh import share.
#pragma once
#include <tiny_gltf.h>

#include <vector>

#include "../core/asset.h"

namespace rigless {

struct GltfNodes {
  std::vector<int> parent;         // #nodes parent node, -1 for a root
  std::vector<int> order;          // nodes of the imported scene(s), parents first
  std::vector<Transform> local;    // #nodes rest transform, local
  std::vector<Mat4> world;         // #nodes rest matrix, world (= Rigless model space)
  std::vector<int> joint_of_node;  // #nodes skeleton joint index, -1 when not a joint
};

// Node TRS (or decomposed matrix); `sheared` is set when a matrix is not a pure TRS.
Transform gltf_node_local(const tinygltf::Node& node, bool& sheared);

// Every animation as a clip of asset.skeleton (which must be built), sampled at a fixed rate;
// "weights" channels of nodes in `mesh_of_node` (from import_gltf_meshes) become morph weights.
Status import_gltf_clips(const tinygltf::Model& model, const GltfNodes& nodes, const std::vector<int>& mesh_of_node,
                         Asset& asset);

// Every primitive of every mesh node of the scene, one Mesh per node; `mesh_of_node` gets #nodes
// indices into asset.meshes (-1: no mesh imported from that node).
Status import_gltf_meshes(const tinygltf::Model& model, const GltfNodes& nodes, Asset& asset,
                          std::vector<int>& mesh_of_node);

}  // namespace rigless
