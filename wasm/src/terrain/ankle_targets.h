// Ankle targets by foot-step phase (§4.1.3): foot up keeps every foot point at least its
// clearance over the ground under it; into and out of foot down blend the displacement to the
// contact target over a number of frames [Kovar et al. 2002], while the input foot moves, and a
// swing that is too short for the displacement carries the rest into the next contact; foot down locks the joint in
// contact (no sliding) and rolls the foot about it, heel -> ball -> toe, tilted onto the plane
// of its down points at their clearances (the rotation between the foot planes). At contact the
// foot takes the ground's slope; a foot across a step edge moves along its length onto one tread.
#pragma once
#include <cstdint>
#include <vector>

#include "../ground/ground.h"
#include "capture_floor.h"

namespace rigless {

struct AnkleTargetOptions {
  int blend_in = 8;        // frames to blend into a contact, >= 0
  int blend_out = 8;       // frames to blend out of a contact, >= 0
  float clearance = 0.0f;  // metres kept over each point's own clearance while the foot is up
  ProjectOptions project;  // ray casts to the ground
  int first = 0;           // first analysed frame: a point down there was already settled before it
  float toe_limit = 0.5236f;  // rad the toe bend (toe_bend.h) may raise a bent toe's tip by
};

// One leg of the clip, already moved by the root projection. All model space.
struct LegMotion {
  std::vector<Vec3> ankle_position;               // #frames
  std::vector<Quat> ankle_rotation;               // #frames
  std::vector<std::vector<Vec3>> point_offset;    // #P x #frames foot point in the ankle's frame
  std::vector<std::vector<uint8_t>> down;         // #P x #frames contacts
  std::vector<float> clearance;                   // #P height of each point over the floor in contact
  std::vector<std::vector<float>> input_height;   // #P x #frames height over the capture floor (input)
  // A toe tip that a toe bend places (toe_bend.h), -1 for none: it leaves the foot plane as heel
  // and ball settle after touching down, which then fit the foot alone, and rejoins it over the
  // blend frames after one of them lifts; while the foot is planted the clearance lift leaves it
  // to the toe bend (a tip the capture curls into the floor would lift the locked foot).
  int bent_toe = -1;
  int bent_toe_ball = -1;  // the slot of the ball joint it hangs from
  // #frames (or empty): inside a stretch in which one of the points moves slower than 0.15 m/s
  // horizontally in the input for more than 5 frames, a contact by motion.h's rule. The
  // blends out of and into a contact run outside those frames.
  std::vector<uint8_t> slow;
  // #P x #frames (or empty): each point's own slow stretches (as `slow`), where a lock holds it.
  std::vector<std::vector<uint8_t>> point_slow;
};

struct AnkleTargets {
  std::vector<Vec3> position;    // #frames ankle target, model space
  std::vector<Quat> rotation;    // #frames
  std::vector<int> pivot;        // #frames foot point locked on that frame, -1 while the foot is up
};

void ankle_targets(const LegMotion& leg, const Ground& ground, const CaptureFloor& floor,
                   const AnkleTargetOptions& options, AnkleTargets& out);

}  // namespace rigless
