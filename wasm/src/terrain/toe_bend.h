// The toe joint bent on its own (§4.1.3 rolling heel -> ball -> toe): the leg's IK places the
// ankle and the foot's pitch from the heel and ball, and one rigid foot cannot also rest the toe
// tip on curved or sloped ground while the input bends the toes. So where the toe is down the
// ball joint turns about the foot's side axis until the toe tip stands at its clearance over the
// ground under it, within a bend limit; the bend fades in and out over the blend frames around
// each toe contact and never takes a swinging toe below its clearance.
#pragma once
#include <cstdint>
#include <vector>

#include "../core/clip.h"
#include "../ground/ground.h"
#include "capture_floor.h"
#include "feet.h"

namespace rigless {

// The slot in leg.points of a toe tip that hangs from the leg's ball joint (a real joint, child
// of the ankle), or -1 when the foot has no such toe to bend.
int bendable_toe(const Skeleton& skeleton, const Leg& leg);

// The turn (radians) that brings a tip at `tip` about `ball` to height `target_y`: positive
// raises the tip. The tip reaches the nearest height on its circle
// when the target is out of reach. Axis of the turn: toe_bend_axis(ball, tip).
float toe_bend_angle(const Vec3& ball, const Vec3& tip, float target_y);
Vec3 toe_bend_axis(const Vec3& ball, const Vec3& tip);  // unit, horizontal; zero when the tip is over the ball

struct ToeBendOptions {
  int blend = 8;           // frames the bend fades in before and out after a toe contact
  float limit = 0.5236f;   // rad: how far the bend may go beyond the input's toe, or beyond its rest angle
  ProjectOptions project;  // ray casts to the ground
};

// Bends the toe of `leg` (slot toe_slot, see bendable_toe) on every frame of `clip` (in place,
// model space = world): down is #frames toe contacts, foot_down #frames the foot is planted on
// another point (there a tip below its clearance is raised to it: the ankle targets leave it to
// the toe), slow #frames the input tip is in a slow stretch (slow_stretches), clearance the toe
// tip's height over the ground in contact, floor the fallback where no ground is hit. The tip is
// held on its spot over each run of contact or slow frames on the planted foot (the toe turns
// about the vertical too, within the limit). Returns the largest |bend| (rad).
float bend_toe(const Skeleton& skeleton, const Leg& leg, int toe_slot, const std::vector<uint8_t>& down,
               const std::vector<uint8_t>& foot_down, const std::vector<uint8_t>& slow, float clearance,
               const Ground& ground, const CaptureFloor& floor, const ToeBendOptions& options, Clip& clip);

}  // namespace rigless
