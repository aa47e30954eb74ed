// Frame numbers to interpolation parameter: frames 0..N, the first `hold` frames stay on the
// neutral, then the parameter runs 0 -> 1 with linear timing or an ease-in/out. With `settle`
// the last frames decelerate into the target: the motion runs at constant speed, then over the
// last S frames its speed falls linearly to zero (C1 where the settle starts), so the target is
// reached at rest as a cloth settles; the ease is applied on top.
#pragma once
#include "../core/status.h"

namespace rigless::preroll {

enum class Ease { linear, smooth };

struct PrerollTiming {
  int frames = 0;  // N >= 1: the sequence has frames 0..N, frame N is the target
  int hold = 0;    // frames 0..hold show the neutral; 0 <= hold < N
  int settle = 0;  // the last frames decelerating into the target; 0 <= settle <= N - hold
  Ease ease = Ease::linear;

  Status validate() const;
  // u in [0, 1] at a frame (clamped outside 0..N): smooth is the smoothstep 3u^2 - 2u^3 of the
  // settled motion.
  double parameter(double frame) const;
};

}  // namespace rigless::preroll
