// The ground a clip is adapted to: a triangle mesh (from OBJ/GLB/glTF or a height field) with
// a bounding-volume tree, and the projection of points onto it along a ray.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../core/mesh.h"
#include "../core/status.h"
#include "aabb_tree.h"

namespace rigless {

// A ground that is one regular lattice of vertices in x, z (a height field, the bumps preset),
// two triangles per cell in one of the two layouts those write: a vertical ray then finds its
// cell directly instead of walking the tree.
struct GroundLattice {
  bool valid = false;
  int nx = 0, nz = 0;          // vertices along a row, rows; vertex iz * nx + ix
  bool height_field = false;   // cell triangles {a, c, b}, {b, c, d} (else {a, b, c}, {b, d, c})
  float x0 = 0, z0 = 0;        // vertex 0 (x, z)
  float inv[4] = {0, 0, 0, 0}; // (x, z) - (x0, z0) -> (ix, iz): row-major 2x2
};

// The ground's area by facing and its bounds, what guess_ground_frame reads (measured once by
// index_ground: a crowd adapts every agent on one ground).
struct GroundAreas {
  double total = 0, facing_y = 0, facing_z = 0;  // triangle area, and the part within 30° of ±Y / ±Z
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
};

struct Ground {
  std::vector<Vec3> positions;                     // #V world space (metres, +Y up)
  std::vector<std::array<uint32_t, 3>> triangles;  // #F
  AabbTree tree;
  GroundLattice lattice;
  GroundAreas areas;
};

// Merges the triangles of all meshes (their positions taken as world space) into one ground.
// Fails naming the input when there is no triangle or a non-finite vertex.
Status make_ground(const std::vector<Mesh>& meshes, const std::string& what, Ground& out);

// Builds the ground's tree, finds its lattice and measures its areas; again after its
// positions change.
void index_ground(Ground& ground);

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
