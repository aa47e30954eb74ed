// Which way a standing figure faces and which way is up, found from the mesh rather than assumed:
// its left-right axis is the coordinate axis across which its silhouettes are mirror images; up
// is the longer of the other two, pointing away from the end whose slice spreads wide (two
// feet) towards the narrow one (the crown of the head); facing is where the feet point.
#pragma once
#include "body_mesh.h"

namespace rigless::autorig {

struct BodyFrame {
  Vec3 left = Vec3::UnitX();    // the figure's left, model space unit vector
  Vec3 up = Vec3::UnitY();
  Vec3 facing = Vec3::UnitZ();  // left = up x facing (right-handed)
  Vec3 origin = Vec3::Zero();   // on the floor, centred left-right and front-back
  float height = 0;             // extent along up
  float depth = 0;              // extent along facing
  float width = 0;              // extent along left

  // Canonical coordinates (x left, y up from the floor, z forward) of a model-space point, and back.
  Vec3 to_body(const Vec3& p) const { return {left.dot(p - origin), up.dot(p - origin), facing.dot(p - origin)}; }
  Vec3 to_model(const Vec3& q) const { return origin + q.x() * left + q.y() * up + q.z() * facing; }
};

// body  welded mesh; out  the frame. Fails when no axis looks like a left-right mirror axis.
Status detect_body_frame(const BodyMesh& body, BodyFrame& out);

}  // namespace rigless::autorig
