// Cross-sections ("rings"): the loops where a plane cuts the mesh. A ring is recorded on the
// mesh as the edges it crosses and where, so the same ring can be read off any shape of the
// same topology (a posed mesh) and its centroid recomputed there.
#pragma once
#include <vector>

#include "body_mesh.h"

namespace rigless::autorig {

struct RingCrossing {
  uint32_t a = 0, b = 0;  // the welded vertices of the crossed edge
  float t = 0;            // the crossing point is (1 - t) * p[a] + t * p[b]
};

struct Ring {
  std::vector<RingCrossing> crossings;  // in order along the loop
  std::vector<uint32_t> faces;          // the triangles the ring cuts
  bool closed = false;                  // false where the loop runs off an open boundary
};

// All loops where the plane through `origin` with unit `normal` cuts body (model space).
void cut_mesh(const BodyMesh& body, const Vec3& origin, const Vec3& normal, std::vector<Ring>& out);

// The ring's points on a shape: positions  #W welded positions; out  #crossings.
void ring_points(const Ring& ring, const std::vector<Vec3>& positions, std::vector<Vec3>& out);

// Area centroid of the ring's polygon (fan from the point mean, signed along the ring's
// Newell normal); the point mean when the polygon has no area.
Vec3 ring_centroid(const std::vector<Vec3>& points);

// Index of the loop around `point`: the largest closed loop whose polygon, projected on the
// plane, winds around the point; otherwise the loop nearest to the point if it is within
// max_distance; -1 when there is none.
int pick_ring(const std::vector<Ring>& rings, const std::vector<Vec3>& positions, const Vec3& point, const Vec3& normal,
              float max_distance);

// Rotation that best carries the ring's rest points about their centroid onto its posed points
// (Kabsch, never a reflection): posed ~ R * (rest - rest_centroid) + posed_centroid.
Quat ring_rotation(const std::vector<Vec3>& rest, const std::vector<Vec3>& posed);

}  // namespace rigless::autorig
