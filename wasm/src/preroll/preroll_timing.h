// Frame numbers to interpolation parameter: frames 0..N, the first `hold` frames stay on the
// neutral, then the parameter runs 0 -> 1 with linear timing or an ease-in/out.
#pragma once
#include "../core/status.h"

namespace rigless::preroll {

enum class Ease { linear, smooth };

struct PrerollTiming {
  int frames = 0;  // N >= 1: the sequence has frames 0..N, frame N is the target
  int hold = 0;    // frames 0..hold show the neutral; 0 <= hold < N
  Ease ease = Ease::linear;

  Status validate() const;
  // u in [0, 1] at a frame (clamped outside 0..N): smooth is the smoothstep 3u^2 - 2u^3.
  double parameter(double frame) const;
};

}  // namespace rigless::preroll
