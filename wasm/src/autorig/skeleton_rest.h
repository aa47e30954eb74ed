// Skeleton Rest (seed section 5.2.1): a CMU skeleton for a human mesh in a rest pose, A-pose or
// T-pose, step by step:
//   1. weld the mesh and find its body frame (left, up, facing, height);
//   2. landmarks: crotch, hand tips (furthest reach left and right), toe tips, crown;
//   3. first estimates of the joints from body proportions along the limbs between landmarks;
//   4. rings: cross-sections orthogonal to each bone through the estimates, moving the joints to
//      the rings' centroids (limb axes through ring centroids), twice;
//   5. record the rings on the mesh and, per joint, which rings carry it to another pose.
// Refuses meshes that do not look like a standing human (no two legs, no two arms, no neck).
#pragma once
#include <vector>

#include "auto_rig.h"

namespace rigless::autorig {

struct SkeletonRestJob {
  std::vector<Vec3> positions;      // #V rest-pose vertex positions, model space
  std::vector<Triangle> triangles;  // #F counter-clockwise triangles into positions

  // Fails on an empty mesh or bad indices.
  Status validate() const;
  // Validates, then builds out (replaced).
  Status run(AutoRig& out) const;
};

}  // namespace rigless::autorig
