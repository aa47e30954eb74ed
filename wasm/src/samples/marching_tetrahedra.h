// Polygonises the zero level set of a scalar field sampled on a regular grid, splitting every
// cell into six tetrahedra around its main diagonal (the same split in every cell, so faces
// match). The result is a closed, edge-manifold, consistently oriented triangle mesh whenever
// the field is positive on the grid's boundary.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "../core/transform.h"

namespace rigless {

struct GridSpec {
  Vec3 origin = Vec3::Zero();  // model-space position of grid point (0, 0, 0)
  float cell = 0.01f;          // edge length of a cell, metres
  int nx = 0, ny = 0, nz = 0;  // grid points per axis (cells = points - 1)
  // If > 0, a bound on how fast the field changes (1 for a distance field): blocks of grid
  // points far from the surface then take the sign of one sample instead of being evaluated.
  float lipschitz = 0.0f;
};

// field: signed value per model-space point, negative inside.
// V: #V x 3 vertex positions on the grid's edges (linear interpolation of the field);
// F: #F triangles, counter-clockwise seen from outside (normals point to positive field).
void marching_tetrahedra(const std::function<float(const Vec3&)>& field, const GridSpec& grid, std::vector<Vec3>& V,
                         std::vector<std::array<uint32_t, 3>>& F);

}  // namespace rigless
