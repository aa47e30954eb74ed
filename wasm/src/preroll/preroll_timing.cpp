#include "preroll_timing.h"

#include <algorithm>
#include <string>

namespace rigless::preroll {

Status PrerollTiming::validate() const {
  if (frames < 1) return Status::error("frames must be at least 1 (got " + std::to_string(frames) + ")");
  if (hold < 0 || hold >= frames)
    return Status::error("hold must be in 0.." + std::to_string(frames - 1) + " (got " + std::to_string(hold) + ")");
  return Status::success();
}

double PrerollTiming::parameter(double frame) const {
  const double u = std::clamp((frame - hold) / static_cast<double>(frames - hold), 0.0, 1.0);
  return ease == Ease::smooth ? u * u * (3.0 - 2.0 * u) : u;
}

}  // namespace rigless::preroll
