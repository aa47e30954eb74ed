// The ground a clip is adapted to: a triangle mesh (from OBJ/GLB/glTF or a height field) with
// a bounding-volume tree, and the projection of points onto it along a ray.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "../core/mesh.h"
#include "../core/status.h"
#include "aabb_tree.h"

namespace rigless {

struct Ground {
  std::vector<Vec3> positions;                     // #V world space (metres, +Y up)
  std::vector<std::array<uint32_t, 3>> triangles;  // #F
  AabbTree tree;
};

// Merges the triangles of all meshes (their positions taken as world space) into one ground.
// Fails naming the input when there is no triangle or a non-finite vertex.
Status make_ground(const std::vector<Mesh>& meshes, const std::string& what, Ground& out);

// heights  #nx*#nz row-major (index iz * nx + ix) heights at x0 + ix*dx, z0 + iz*dz; nx, nz >= 2.
Status make_height_field_ground(const std::vector<float>& heights, int nx, int nz, float x0, float z0, float dx,
                                float dz, Ground& out);

struct ProjectOptions {
  Vec3 direction = Vec3(0, -1, 0);  // ray direction ("down"), normalised by project_to_ground
  float window_above = 0.5f;        // the ray starts this far above the point (against direction)...
  float window_below = 3.0f;        // ...and ends this far below it: the first hit inside wins,
                                    // so a point under a bridge finds the path, not the bridge
};

struct GroundHit {
  bool hit = false;
  Vec3 point = Vec3::Zero();   // world
  Vec3 normal = Vec3::UnitY(); // unit, facing against the ray direction
  int nodes_visited = 0;       // tree nodes the cast touched (for tests of the tree)
};

GroundHit project_to_ground(const Ground& ground, const Vec3& point, const ProjectOptions& options);

}  // namespace rigless
