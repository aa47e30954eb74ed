// Reducing a vertex's skin influences to the four a Mesh keeps (glTF's JOINTS_0/WEIGHTS_0).
#pragma once
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "../core/mesh.h"
#include "mesh_import_notes.h"

namespace rigless {

// The four largest (weight, joint) influences of one vertex, normalised to sum 1; false when all
// weights are zero (joints and weights are then zeros). had_more: there were more than four.
bool strongest_four(std::vector<std::pair<float, int>>& influences, std::array<uint16_t, 4>& joints,
                    std::array<float, 4>& weights, bool& had_more);

// An unskinned mesh node bound to the nearest joint at or above it: every vertex follows `joint`
// with weight 1 from that joint's rest (model space). joint < 0 (no joint above the node) leaves
// the mesh baked and unskinned. Counts which it was in notes.
void bind_rigidly(int joint, const Mat4& joint_rest_model, int joint_count, Mesh& m, MeshImportNotes& notes);

}  // namespace rigless
