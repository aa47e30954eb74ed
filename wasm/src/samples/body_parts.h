// The mannequin's body as an implicit surface: signed-distance primitives placed on the rest
// skeleton, each owned by the joint whose bone carries it, joined by a smooth union.
#pragma once
#include <vector>

#include "../core/skeleton.h"

namespace rigless {

struct BodyPart {
  enum class Kind { kRoundCone, kEllipsoid, kRoundBox };
  Kind kind = Kind::kEllipsoid;
  int joint = 0;                              // owning joint (skin influence)
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();    // round cone: end centres (model space)
  float ra = 0.0f, rb = 0.0f;                 // round cone: end radii
  Vec3 center = Vec3::Zero();                 // ellipsoid / box centre (model space)
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();  // rows: the shape's unit axes in model space
  Vec3 radii = Vec3::Zero();                  // ellipsoid radii / box half extents along axes
  float rounding = 0.0f;                      // box edge radius (inside the half extents)
  Vec3 bound_center = Vec3::Zero();           // sphere holding the part, set by mannequin_body
  float bound_radius = 0.0f;

  // Signed distance (exact for cones and boxes, a close bound for ellipsoids), negative inside.
  float distance(const Vec3& p_model) const;
  // Model-space bounding box corners of the part.
  void bounds(Vec3& lo, Vec3& hi) const;
};

// The mannequin's parts on a skeleton made by mannequin_skeleton() (rest pose, model space).
std::vector<BodyPart> mannequin_body(const Skeleton& skeleton);

// Smooth union of all parts (polynomial smooth minimum with blend radius `blend`, metres).
float body_field(const std::vector<BodyPart>& parts, const Vec3& p_model, float blend);

}  // namespace rigless
