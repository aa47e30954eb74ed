// What Skeleton Rest builds from a rest-pose mesh and every later tool reads: the CMU skeleton,
// the welded mesh and its body frame, and the cross-section rings recorded on the mesh, with
// which rings carry each joint to a posed mesh of the same topology.
#pragma once
#include <string>
#include <vector>

#include "../core/skeleton.h"
#include "body_frame.h"
#include "body_mesh.h"
#include "cross_section.h"

namespace rigless::autorig {

struct RecordedRing {
  Ring ring;
  int joint = -1;         // the joint whose bone the ring cuts (or, on the torso, the nearest joint)
  std::string purpose;    // what the ring measured ("knee", "upper arm 40%", ...), for display
};

struct AutoRig {
  BodyMesh body;                      // the rest mesh, welded; its largest shell only
  std::vector<uint32_t> shell_nearest;  // #V: per input vertex of a smaller shell (eyes, teeth...)
                                      // the body vertex whose weights it takes, else kUnused
  BodyFrame frame;                    // facing, up, height (model space)
  Skeleton skeleton;                  // CMU joints; rest_local = offsets, identity rotations
  std::vector<Vec3> joints_model;     // #J rest joint positions, model space
  std::vector<Vec3> tips_model;       // #J end of each joint's bone: its bone child, or an end
                                      // point on the surface for the leaves (toe, head top, fingertip)
  std::vector<RecordedRing> rings;    // every cross-section the construction kept
  std::vector<std::vector<int>> anchor_rings;  // #J rings whose rigid motion carries the joint (and a leaf's tip)
  std::vector<std::vector<int>> twist_rings;   // #J rings whose rotation gives the joint's frame
  std::vector<std::string> notes;     // what the construction found or assumed, for the user
};

}  // namespace rigless::autorig
