#include "units.h"

#include <cmath>
#include <cstdio>

namespace rigless {

static const LengthUnit kUnits[] = {
    {"metres", 1.0f},    {"decimetres", 0.1f},   {"CMU units", 0.056444f},
    {"inches", 0.0254f}, {"centimetres", 0.01f}, {"millimetres", 0.001f},
};
static const double kTypicalHeight = 1.5;  // metres, see units.h

LengthUnit guess_length_unit(float height) {
  if (!(height > 0.0f) || !std::isfinite(height)) return kUnits[0];
  const LengthUnit* best = &kUnits[0];
  double best_distance = INFINITY;
  for (const LengthUnit& u : kUnits) {
    const double d = std::fabs(std::log(height * static_cast<double>(u.metres_per_unit) / kTypicalHeight));
    if (d < best_distance) best_distance = d, best = &u;
  }
  return *best;
}

std::string format_number(double value, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

std::string describe(const LengthUnit& unit) {
  return std::string(unit.name) + " (" + format_number(unit.metres_per_unit, 6) + " m/unit)";
}

}  // namespace rigless
