// The mesh the auto-rig works on: duplicate vertices (UV seams, split normals, unwelded shells)
// merged, so cross-sections and diffusion see one connected surface where the shape is one.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "../core/status.h"
#include "../core/transform.h"

namespace rigless::autorig {

using Triangle = std::array<uint32_t, 3>;

constexpr uint32_t kUnused = 0xffffffffu;

struct BodyMesh {
  std::vector<Vec3> positions;      // #W welded positions, model space
  std::vector<Triangle> triangles;  // #T triangles over welded vertices (degenerate ones dropped)
  std::vector<uint32_t> weld;       // #V input vertex -> welded vertex, kUnused if no triangle uses it
  int input_vertex_count = 0;
  int shell_count = 0;              // connected components of the welded triangles
  int boundary_edges = 0;           // edges used by one triangle only (open mesh)
};

// positions  #V model space; triangles  #F into positions. Vertices that no triangle uses are
// left out (weld = kUnused); vertices closer than 1e-6 * bbox diagonal are merged. Fails on an
// empty or non-finite mesh.
Status weld_mesh(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles, BodyMesh& out);

// The largest shell (by area) of a welded mesh as the body the rig is built on: `main` keeps
// the input numbering, with the other shells' vertices mapped to kUnused (they neither cut rings
// nor take part in the diffusion); nearest  #V (output): per input vertex of another shell the
// main shell's welded vertex nearest to it in the rest pose (its skin weights are copied), kUnused
// for every other input vertex; returns the main shell's share of the total area (1 for one shell).
float keep_largest_shell(const BodyMesh& all, BodyMesh& main, std::vector<uint32_t>& nearest);

// Welded positions of another shape of the same input topology: the mean of the input vertices
// that merged into each welded vertex. input  #V; out  #W.
void welded_positions(const BodyMesh& body, const std::vector<Vec3>& input, std::vector<Vec3>& out);

}  // namespace rigless::autorig
