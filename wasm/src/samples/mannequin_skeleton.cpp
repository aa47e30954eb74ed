#include "mannequin_skeleton.h"

#include <cmath>

namespace rigless {

namespace {

void add(Skeleton& s, const char* name, const char* parent, const Vec3& offset) {
  s.names.push_back(name);
  s.parents.push_back(parent ? s.find(parent) : -1);
  Transform t;
  t.translation = offset;
  s.rest_local.push_back(t);
}

// side = +1 for Left (+X), -1 for Right; names are built from the CMU pattern.
void add_leg(Skeleton& s, int side) {
  const std::string L = side > 0 ? "Left" : "Right";
  const std::string hip = side > 0 ? "LHipJoint" : "RHipJoint";
  const float x = static_cast<float>(side);
  add(s, hip.c_str(), "Hips", Vec3(0.05f * x, -0.02f, 0.0f));
  add(s, (L + "UpLeg").c_str(), hip.c_str(), Vec3(0.045f * x, -0.03f, 0.0f));  // hip socket, y 0.93
  add(s, (L + "Leg").c_str(), (L + "UpLeg").c_str(), Vec3(0.0f, -0.43f, 0.0f));  // knee
  add(s, (L + "Foot").c_str(), (L + "Leg").c_str(), Vec3(0.0f, -0.42f, 0.0f));   // ankle, y 0.08
  add(s, (L + "ToeBase").c_str(), (L + "Foot").c_str(), Vec3(0.0f, -0.08f, 0.13f));  // ball
  add(s, (L + "Toe_End").c_str(), (L + "ToeBase").c_str(), Vec3(0.0f, 0.0f, 0.06f));  // toe tip
  add(s, (L + "Heel").c_str(), (L + "Foot").c_str(), Vec3(0.0f, -0.08f, -0.05f));
}

void add_arm(Skeleton& s, int side) {
  const std::string L = side > 0 ? "Left" : "Right";
  const float x = static_cast<float>(side);
  const float c = std::sqrt(0.5f);
  const Vec3 down(c * x, -c, 0.0f);  // A-pose: 45° below horizontal, outwards
  add(s, (L + "Shoulder").c_str(), "Spine1", Vec3(0.03f * x, 0.11f, -0.01f));
  add(s, (L + "Arm").c_str(), (L + "Shoulder").c_str(), Vec3(0.155f * x, 0.04f, -0.01f));
  add(s, (L + "ForeArm").c_str(), (L + "Arm").c_str(), 0.29f * down);
  add(s, (L + "Hand").c_str(), (L + "ForeArm").c_str(), 0.26f * down);
  add(s, (L + "FingerBase").c_str(), (L + "Hand").c_str(), 0.09f * down);
  add(s, (L + "HandIndex1").c_str(), (L + "FingerBase").c_str(), 0.07f * down);
  add(s, (side > 0 ? "LThumb" : "RThumb"), (L + "Hand").c_str(), 0.04f * down + Vec3(0.0f, 0.0f, 0.045f));
}

}  // namespace

Skeleton mannequin_skeleton() {
  Skeleton s;
  add(s, "Hips", nullptr, Vec3(0.0f, 0.98f, 0.0f));
  add_leg(s, +1);
  add_leg(s, -1);
  add(s, "LowerBack", "Hips", Vec3(0.0f, 0.05f, -0.01f));
  add(s, "Spine", "LowerBack", Vec3(0.0f, 0.11f, -0.005f));
  add(s, "Spine1", "Spine", Vec3(0.0f, 0.14f, 0.015f));
  add(s, "Neck", "Spine1", Vec3(0.0f, 0.16f, -0.02f));
  add(s, "Neck1", "Neck", Vec3(0.0f, 0.07f, 0.01f));
  add(s, "Head", "Neck1", Vec3(0.0f, 0.07f, 0.01f));
  add(s, "Head_End", "Head", Vec3(0.0f, 0.17f, 0.0f));
  add_arm(s, +1);
  add_arm(s, -1);
  return s;
}

}  // namespace rigless
