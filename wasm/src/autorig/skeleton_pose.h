// Skeleton Pose (seed section 5.2.2): the rest rings carried to a posed mesh of the same
// topology give the posed skeleton. Each ring's rigid motion (its crossings read off the posed
// mesh, Kabsch-fitted to the rest crossings) carries the joints anchored to it; a joint's frame
// is the mean rotation of its bone's rings, turned so its bone points at its posed child (the
// ring gives the stable twist about the bone).
#pragma once
#include <vector>

#include "auto_rig.h"

namespace rigless::autorig {

struct PosedSkeleton {
  std::vector<Vec3> joints_model;  // #J posed joint positions, model space
  std::vector<Vec3> tips_model;    // #J posed bone ends
  std::vector<Quat> rotations_model;  // #J joint rotations relative to the rest pose (rest frames are identity)
  std::vector<Transform> local;    // #J local transforms for rig.skeleton (FK gives the two above)
};

struct SkeletonPoseJob {
  const AutoRig* rig = nullptr;   // from SkeletonRestJob
  std::vector<Vec3> positions;    // #V posed positions of the rest mesh's input vertices

  // Fails without a rig or when the vertex count differs from the rest mesh.
  Status validate() const;
  Status run(PosedSkeleton& out) const;
};

// The rest pose as a PosedSkeleton (identity rotations).
PosedSkeleton rest_pose(const AutoRig& rig);

}  // namespace rigless::autorig
