// Parameters of the terrain adaptation. The one definition (name, default, range, unit, help)
// is wasm/js/params/terrain.mjs; these defaults mirror it for C++ callers and a unit test keeps
// the two equal.
#pragma once

#include "../core/transform.h"

namespace rigless {

// Where the capture floor's level comes from (its tilt is always fitted to the contacts).
enum class FloorLevel {
  file,      // y = 0 through the file's origin: the ground the capture stood on
  contacts,  // the lowest foot point's contact level: clips exported with an offset root
  height,    // floor_height metres
};

struct TerrainParams {
  float speed_threshold = 0.5f;     // m/s: a foot point slower than this may be down
  float height_threshold = 0.05f;   // m over its own clearance: a foot point lower than this may be down
  int median_window = 5;            // frames of the contact median filter (odd)
  FloorLevel floor_level = FloorLevel::file;
  float floor_height = 0.0f;        // m: the capture floor's level with FloorLevel::height
  float root_halflife = 0.15f;      // s: spring smoothing the projected root height
  float hip_halflife = 0.1f;        // s: spring smoothing the hip correction across; ramp width of its drop
  int blend_in = 8;                 // frames blended into a contact
  int blend_out = 8;                // frames blended out of a contact
  float clearance = 0.0f;           // m kept over each point's clearance while the foot is up
  float stretch_min = 0.98f;        // leg bones may squash to this times their length
  float stretch_max = 1.03f;        // ...and stretch to this
  bool balance = true;              // counter-balancing by the centre of mass: lean into steps up
  float balance_gain = 0.08f;       // m the centre of mass leans along the walk per m the root ground rises over half a second
  float forward_speed = 0.0f;       // m/s along +Z added to in-place cycles; 0 = see auto_forward
  bool auto_forward = true;         // in-place cycles walk at the speed their supporting foot slides back
  float ray_window_above = 0.5f;    // m: ground casts start this far above a joint...
  float ray_window_below = 3.0f;    // m: ...and end this far below it
  Vec3 ray_direction = Vec3(0, -1, 0);
  float ik_tolerance = 0.001f;      // m
  int ik_iterations = 32;
  float ik_deadlock_step = 0.1745329f;  // rad
};

}  // namespace rigless
