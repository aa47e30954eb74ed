// A generated pre-roll case: the built-in mannequin at rest (A-pose) and the same
// mesh with its left arm raised overhead by its own skin.
#pragma once
#include "../core/status.h"
#include "types.h"

namespace rigless::preroll {

// degrees  turn of the left shoulder (joint LeftArm) about the body's forward axis (+Z), upwards
// from the A-pose's 45 degrees below horizontal (135 points the arm straight up);
// V  #V by 3 rest positions, F  #F by 3, target  #V by 3 posed by dual-quaternion skinning of
// the sample's own weights (outputs). Fails only if the sample cannot be built.
Status mannequin_arm_raise(double degrees, Vertices& V, Faces& F, Vertices& target);

}  // namespace rigless::preroll
