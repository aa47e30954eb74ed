// A ground's frame read from its shape: a ground is mostly floor, so the axis most of its area
// faces is its up axis, and its relief against the figure's legs says its length unit. OBJ has
// no axis or unit metadata (3ds Max and Maya exports are often Z-up, in centimetres), so a
// ground file that does not fit the clip is named as such, and converted on request.
#pragma once
#include <string>
#include <vector>

#include "ground.h"

namespace rigless {

struct GroundFrameGuess {
  float area_facing_y = 0.0f;  // fraction of the area whose normal is within 30° of ±Y
  float area_facing_z = 0.0f;  // ... of ±Z
  bool z_up = false;           // faces ±Z more than ±Y (1.5x and over 40% of the area), and
                               // spreads along Y more than along Z
  float relief = 0.0f;         // extent along the guessed up axis, file units
  float span = 0.0f;           // largest extent across it, file units
  float metres_per_unit = 1.0f;  // 0.01 when the relief is 20 to 2000 leg lengths (centimetres), else 1
};

// leg_length: the figure's rest leg length in metres (0: no unit guess).
GroundFrameGuess guess_ground_frame(const Ground& ground, float leg_length);

// Warnings ("warning: ...") for a guess that does not fit metres, +Y up: the suspected axis or
// unit and the flags that convert it; empty when it fits.
std::vector<std::string> ground_frame_warnings(const GroundFrameGuess& guess);

// Every vertex turned from Z-up to Y-up (x, y, z) -> (x, z, -y) when z_up (a rotation: windings
// keep their sense), then multiplied by metres_per_unit; the tree rebuilt.
void convert_ground_frame(Ground& ground, bool z_up, float metres_per_unit);

// "turned from Z-up to Y-up and scaled by 0.01 m/unit" (for the notes), "" for no change.
std::string describe_ground_conversion(bool z_up, float metres_per_unit);

}  // namespace rigless
