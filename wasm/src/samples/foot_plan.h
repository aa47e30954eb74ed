// Planned foot motion of a walk: where each foot is, in world space, at any time. Stance rolls
// heel -> flat -> ball -> toe tip about a fixed ground point (so the contact point never
// slides); swing is a Hermite curve with ground clearance between consecutive plants.
#pragma once
#include "../core/skeleton.h"

namespace rigless {

// Foot points relative to the ankle at rest (the mannequin's rest foot is flat on y = 0).
struct FootGeometry {
  Vec3 heel = Vec3::Zero();  // heel joint, relative to the ankle
  Vec3 ball = Vec3::Zero();  // ball joint (ToeBase), relative to the ankle
  Vec3 toe = Vec3::Zero();   // toe tip (Toe_End), relative to the ball
};

// World pose of one foot: ankle position, foot pitch about +X (positive = toes down) and the
// toes' bend at the ball relative to the foot (about +X).
struct FootPose {
  Vec3 ankle = Vec3::Zero();
  float pitch = 0.0f;
  float toe_bend = 0.0f;
};

struct FootPlan {
  FootGeometry foot;
  float x = 0.0f;             // lateral position of the heel plants
  float first_strike = 0.0f;  // time of a heel strike, seconds
  float first_heel_z = 0.0f;  // heel plant position along +Z at that strike
  float cycle = 1.0f;         // gait cycle (stride) duration, seconds
  float stride = 1.4f;        // distance between consecutive plants of this foot, metres
  float clearance = 0.03f;    // extra ankle lift at mid-swing, metres

  FootPose at(float time) const;  // any time (plants repeat every cycle, before and after)
};

}  // namespace rigless
