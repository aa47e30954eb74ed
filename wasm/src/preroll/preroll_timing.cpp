#include "preroll_timing.h"

#include <algorithm>
#include <string>

namespace rigless::preroll {

Status PrerollTiming::validate() const {
  if (frames < 1) return Status::error("frames must be at least 1 (got " + std::to_string(frames) + ")");
  if (hold < 0 || hold >= frames)
    return Status::error("hold must be in 0.." + std::to_string(frames - 1) + " (got " + std::to_string(hold) + ")");
  if (settle < 0 || settle > frames - hold)
    return Status::error("settle must be in 0.." + std::to_string(frames - hold) + " (the frames after the hold; got " +
                         std::to_string(settle) + ")");
  return Status::success();
}

double PrerollTiming::parameter(double frame) const {
  const double length = frames - hold, x = std::clamp(frame - hold, 0.0, length);
  // Speed a until the settle, then a (1 - y / S) over its y = 0..S: a (length - S / 2) = 1.
  const double a = 1.0 / (length - 0.5 * settle), start = length - settle;
  const double u = x <= start ? a * x : std::min(1.0, a * (x - 0.5 * (x - start) * (x - start) / settle));
  return ease == Ease::smooth ? u * u * (3.0 - 2.0 * u) : u;
}

}  // namespace rigless::preroll
