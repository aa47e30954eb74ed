#include "ground_frame.h"

#include <algorithm>
#include <cmath>

#include "../io/units.h"

namespace rigless {

GroundFrameGuess guess_ground_frame(const Ground& ground, float leg_length) {
  GroundFrameGuess g;
  const GroundAreas& a = ground.areas;  // measured by index_ground for the positions as they are
  const double total = a.total, facing_y = a.facing_y, facing_z = a.facing_z;
  const Vec3 lo = a.lo, hi = a.hi;
  if (!(total > 0) || !lo.allFinite()) return g;
  g.area_facing_y = static_cast<float>(facing_y / total);
  g.area_facing_z = static_cast<float>(facing_z / total);
  const Vec3 extent = hi - lo;
  g.z_up = g.area_facing_z > 0.4f && g.area_facing_z > 1.5f * g.area_facing_y && extent.y() > extent.z();
  g.relief = g.z_up ? extent.z() : extent.y();
  g.span = std::max(extent.x(), g.z_up ? extent.y() : extent.z());
  // A relief of 20 to 2000 leg lengths (18 m to 1.8 km for a 0.9 m leg) is stairs, ramps or
  // bumps modelled in centimetres far more often than a mountain walked in metres: warned about.
  if (leg_length > 0 && g.relief > 20.0f * leg_length && g.relief <= 2000.0f * leg_length) g.metres_per_unit = 0.01f;
  return g;
}

std::vector<std::string> ground_frame_warnings(const GroundFrameGuess& g) {
  std::vector<std::string> out;
  if (g.z_up)
    out.push_back("warning: the ground looks Z-up (" + format_number(100 * g.area_facing_z) +
                  "% of its area faces ±Z, " + format_number(100 * g.area_facing_y) +
                  "% ±Y): convert it with --terrain-up z");
  if (g.metres_per_unit != 1.0f)
    out.push_back(
        "warning: the ground's relief is " + format_number(g.relief) +
        " m, tens of the figure's leg lengths: it looks like centimetres (convert it with --terrain-unit-scale " +
        format_number(g.metres_per_unit, 6) + ")");
  return out;
}

void convert_ground_frame(Ground& ground, bool z_up, float metres_per_unit) {
  for (Vec3& p : ground.positions) p = (z_up ? Vec3(p.x(), p.z(), -p.y()) : p) * metres_per_unit;
  index_ground(ground);
}

std::string describe_ground_conversion(bool z_up, float metres_per_unit) {
  std::string s;
  if (z_up) s = "turned from Z-up to Y-up";
  if (metres_per_unit != 1.0f)
    s += (s.empty() ? "" : " and ") + std::string("scaled by ") + format_number(metres_per_unit, 6) + " m/unit";
  return s;
}

}  // namespace rigless
