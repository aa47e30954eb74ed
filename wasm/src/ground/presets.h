// Generated grounds for tests and the walk view's presets: flat, stairs, slope, bumps. Each is
// laid out along a heading from an origin: before the origin the ground is flat at origin.y.
#pragma once
#include <string>

#include "../core/mesh.h"

namespace rigless {

struct GroundPreset {
  std::string kind = "flat";    // "flat", "stairs", "slope" or "bumps"
  Vec3 origin = Vec3::Zero();   // world; where the feature starts
  float heading = 0.0f;         // radians about +Y; 0 = the feature runs along +Z
  float extent = 20.0f;         // metres covered on each side of the origin
  float riser = 0.17f;          // stairs: metres per step, negative for stairs down
  float tread = 0.30f;          // stairs: metres per step along the heading
  int count = 10;               // stairs: steps
  float slope_degrees = 12.0f;  // slope: angle, negative goes down
  float slope_length = 10.0f;   // slope: metres along the heading before it levels off
  float amplitude = 0.05f;      // bumps: metres
  float wavelength = 1.0f;      // bumps: metres
  float spacing = 0.05f;        // bumps: grid spacing, metres
};

// The preset as a triangle mesh (world space); fails naming the bad field.
Status make_preset_ground(const GroundPreset& preset, Mesh& out);

}  // namespace rigless
