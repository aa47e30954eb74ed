#include "skeleton_rest.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cmu_skeleton.h"

namespace rigless::autorig {

namespace {

// Proportions in units of the body height, measured from the floor (y) or the midline (x).
constexpr float kHipAboveCrotch = 0.06f;    // hip joint centre above the crotch
constexpr float kKneeAlongLeg = 0.49f;       // knee between ankle and hip, by height
constexpr float kAnkleHeight = 0.045f;      // ankle joint height
constexpr float kShoulderBelowNeck = 0.065f;  // first estimate of the shoulder height below the neck
constexpr float kShoulderWidth = 0.52f;     // first estimate of its distance from the midline, in chest widths
constexpr float kElbowAlongArm = 0.38f;     // elbow along the shoulder -> fingertip path
constexpr float kWristAlongArm = 0.74f;     // wrist along it
constexpr float kHandAlongHand = 0.3f;      // hand joint along wrist -> fingertip

Vec3 lerp(const Vec3& a, const Vec3& b, float t) { return a + t * (b - a); }

// Point of the line through a and b at height y (the line must not be horizontal).
Vec3 at_height(const Vec3& a, const Vec3& b, float y) {
  const float dy = b.y() - a.y();
  if (std::abs(dy) < 1e-6f) return Vec3(a.x(), y, a.z());
  return lerp(a, b, (y - a.y()) / dy);
}

// Closest point to p on the line through a and b.
Vec3 project_on_line(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = (b - a).normalized();
  return a + d * d.dot(p - a);
}

class Builder {
 public:
  explicit Builder(const AutoRig& rig) {
    canon_.triangles = rig.body.triangles;
    canon_.positions.reserve(rig.body.positions.size());
    for (const Vec3& p : rig.body.positions) canon_.positions.push_back(rig.frame.to_body(p) / rig.frame.height);
  }
  const std::vector<Vec3>& points() const { return canon_.positions; }

  // Ring through `point` orthogonal to `normal` (body units); false when the plane misses.
  bool ring_at(const Vec3& point, const Vec3& normal, Vec3& centroid, Ring* out = nullptr, float reach = 0.08f) {
    const Vec3 n = normal.normalized();
    cut_mesh(canon_, point, n, cuts_);
    const int r = pick_ring(cuts_, canon_.positions, point, n, reach);
    if (r < 0) return false;
    ring_points(cuts_[r], canon_.positions, pts_);
    centroid = ring_centroid(pts_);
    if (out) *out = cuts_[r];
    return true;
  }
  // Left-right width of the last ring.
  float last_width() const {
    float lo = 1e9f, hi = -1e9f;
    for (const Vec3& p : pts_) lo = std::min(lo, p.x()), hi = std::max(hi, p.x());
    return hi - lo;
  }

  // Ring as ring_at, kept in the rig for joint `joint`; returns its index or -1.
  int record(AutoRig& rig, const Vec3& point, const Vec3& normal, int joint, const std::string& purpose,
             Vec3& centroid) {
    Ring ring;
    if (!ring_at(point, normal, centroid, &ring)) return -1;
    rig.rings.push_back({ring, joint, purpose});
    return static_cast<int>(rig.rings.size()) - 1;
  }

 private:
  BodyMesh canon_;
  std::vector<Ring> cuts_;
  std::vector<Vec3> pts_;
};

void add(std::vector<int>& list, int ring) {
  if (ring >= 0) list.push_back(ring);
}

}  // namespace

Status SkeletonRestJob::validate() const {
  if (positions.empty() || triangles.empty()) return Status::error("the rest mesh is empty");
  for (size_t f = 0; f < triangles.size(); ++f)
    for (uint32_t v : triangles[f])
      if (v >= positions.size())
        return Status::error("rest mesh triangle " + std::to_string(f) + " uses missing vertex " + std::to_string(v));
  return Status::success();
}

Status SkeletonRestJob::run(AutoRig& rig) const {
  rig = AutoRig{};
  Status s = validate();
  if (!s) return s;
  // 1. Weld, body frame.
  BodyMesh welded;
  s = weld_mesh(positions, triangles, welded);
  if (!s) return Status::error("rest mesh: " + s.message);
  const float main_share = keep_largest_shell(welded, rig.body, rig.shell_nearest);
  if (main_share < 0.5f)
    return Status::error("the mesh has " + std::to_string(welded.shell_count) +
                         " separate shells and the largest holds only " +
                         std::to_string(std::lround(100 * main_share)) +
                         "% of the surface: the auto-rig needs one body shell (the Poisson route takes any mesh)");
  s = detect_body_frame(rig.body, rig.frame);
  if (!s) return s;
  Builder b(rig);
  const std::vector<Vec3>& q = b.points();  // body coordinates in units of the height
  const int J = kCmuJointCount;
  std::vector<Vec3> joint(J, Vec3::Zero()), tip(J, Vec3::Zero());
  rig.anchor_rings.assign(J, {});
  rig.twist_rings.assign(J, {});
  const Vec3 up = Vec3::UnitY();

  // 2. Landmarks. Crotch: the lowest surface point near the midline between knee and chest.
  float crotch = std::numeric_limits<float>::max();
  for (const Vec3& p : q)
    if (std::abs(p.x()) < 0.02f && p.y() > 0.3f && p.y() < 0.7f) crotch = std::min(crotch, p.y());
  if (crotch > 0.65f)
    return Status::error("no gap between the legs found: the mesh does not look like a standing human");
  // Hand tips: the furthest reach left and right above the knees; toe tips: furthest forward per foot.
  int hand_tip[2] = {-1, -1}, toe_tip[2] = {-1, -1};
  for (int v = 0; v < static_cast<int>(q.size()); ++v) {
    const Vec3& p = q[v];
    for (int side = 0; side < 2; ++side) {
      const float sx = side == 0 ? p.x() : -p.x();
      if (p.y() > 0.3f && (hand_tip[side] < 0 || sx > (side == 0 ? q[hand_tip[side]].x() : -q[hand_tip[side]].x())))
        hand_tip[side] = v;
      if (p.y() < 0.08f && sx > 0 && (toe_tip[side] < 0 || p.z() > q[toe_tip[side]].z())) toe_tip[side] = v;
    }
  }
  for (int side = 0; side < 2; ++side) {
    if (toe_tip[side] < 0)
      return Status::error(std::string("no ") + (side ? "right" : "left") + " foot found on the floor");
    if (std::abs(q[hand_tip[side]].x()) < 0.15f)
      return Status::error(
          std::string("no ") + (side ? "right" : "left") +
          " arm found reaching out from the body: the mesh does not look like a human in A-pose or T-pose");
  }

  // Torso: depth of the body's core, then the pelvis.
  float torso_z = 0;
  {
    double sum = 0;
    int n = 0;
    for (const Vec3& p : q)
      if (std::abs(p.x()) < 0.05f && p.y() > 0.6f && p.y() < 0.75f) sum += p.z(), ++n;
    if (!n) return Status::error("no torso found on the midline");
    torso_z = static_cast<float>(sum / n);
  }
  const float hip_y = crotch + kHipAboveCrotch;
  Vec3 pelvis;
  if (!b.ring_at({0, hip_y, torso_z}, up, pelvis)) return Status::error("no pelvis cross-section found");

  // 3-4. Legs: follow each leg down with horizontal rings, then cut orthogonal to the bones.
  for (int side = 0; side < 2; ++side) {
    const float sx = side == 0 ? 1.0f : -1.0f;
    const int hipjoint = side == 0 ? kLHipJoint : kRHipJoint, femur = hipjoint + 1, tibia = femur + 1, foot = tibia + 1,
              toes = foot + 1;
    std::vector<Vec3> column;  // ring centroids from the thigh down
    Vec3 c(sx * 0.08f, crotch - 0.03f, pelvis.z());
    for (float y = crotch - 0.03f; y > 0.075f; y -= 0.02f) {
      Vec3 next;
      if (!b.ring_at({c.x(), y, c.z()}, up, next, nullptr, 0.1f) || sx * next.x() < 0.01f)
        return Status::error(
            std::string("the ") + (side ? "right" : "left") +
            " leg could not be followed down from the hip: the mesh does not look like a standing human");
      column.push_back(c = next);
    }
    auto column_at = [&](float y) {  // centroid interpolated at height y (column runs downwards)
      for (size_t i = 1; i < column.size(); ++i)
        if (column[i].y() <= y) return at_height(column[i - 1], column[i], y);
      return column.back();
    };
    const float knee_y = kAnkleHeight + kKneeAlongLeg * (hip_y - kAnkleHeight);
    Vec3 knee = column_at(knee_y);
    Vec3 hip = at_height(column_at(crotch - 0.05f), column_at(knee_y + 0.06f), hip_y);
    Vec3 ankle = at_height(column_at(0.17f), column.back(), kAnkleHeight);
    for (int pass = 0; pass < 2; ++pass) {
      const bool last = pass == 1;
      const size_t mark = rig.rings.size();
      const Vec3 thigh = knee - hip, shin = ankle - knee;
      Vec3 t40, t60, t80, k, s25, s50, s75;
      const int r40 = b.record(rig, lerp(hip, knee, 0.4f), thigh, femur, "thigh 40%", t40);
      const int r60 = b.record(rig, lerp(hip, knee, 0.6f), thigh, femur, "thigh 60%", t60);
      const int r80 = b.record(rig, lerp(hip, knee, 0.8f), thigh, femur, "thigh 80%", t80);
      const int rk = b.record(rig, knee, (ankle - hip), tibia, "knee", k);
      const int s25r = b.record(rig, lerp(knee, ankle, 0.25f), shin, tibia, "shin 25%", s25);
      const int s50r = b.record(rig, lerp(knee, ankle, 0.5f), shin, tibia, "shin 50%", s50);
      const int s75r = b.record(rig, lerp(knee, ankle, 0.75f), shin, tibia, "shin 75%", s75);
      if (r40 < 0 || r60 < 0 || rk < 0 || s50r < 0 || s75r < 0)
        return Status::error(std::string("the ") + (side ? "right" : "left") + " leg has no cross-section at the knee");
      hip = at_height(t40, t60, hip_y);
      knee = k;
      ankle = at_height(s50, s75, kAnkleHeight);
      if (!last) {
        rig.rings.resize(mark);
        continue;
      }
      add(rig.anchor_rings[femur], r40), add(rig.anchor_rings[femur], r60);
      add(rig.twist_rings[femur], r40), add(rig.twist_rings[femur], r60), add(rig.twist_rings[femur], r80);
      add(rig.anchor_rings[tibia], rk), add(rig.anchor_rings[tibia], r80), add(rig.anchor_rings[tibia], s25r);
      add(rig.twist_rings[tibia], s25r), add(rig.twist_rings[tibia], s50r), add(rig.twist_rings[tibia], s75r);
      add(rig.anchor_rings[foot], s50r), add(rig.anchor_rings[foot], s75r);
    }
    const Vec3 toe = q[toe_tip[side]];
    Vec3 forward = toe - ankle;
    forward.y() = 0;
    Vec3 mid;
    const int rf = b.record(rig, Vec3(0.5f * (ankle.x() + toe.x()), 0.4f * kAnkleHeight, 0.5f * (ankle.z() + toe.z())),
                            forward, foot, "mid foot", mid);
    add(rig.twist_rings[foot], rf), add(rig.twist_rings[toes], rf), add(rig.anchor_rings[toes], rf);
    if (rf < 0)
      add(rig.anchor_rings[toes], rig.anchor_rings[foot].back()),
          add(rig.twist_rings[toes], rig.twist_rings[tibia].back());
    joint[hipjoint] = pelvis;  // lhipjoint starts at the root, its bone runs to the hip
    joint[femur] = hip;
    joint[tibia] = knee;
    joint[foot] = ankle;
    joint[toes] = Vec3(lerp(ankle, toe, 0.75f).x(), 0.25f * kAnkleHeight, lerp(ankle, toe, 0.75f).z());
    tip[toes] = toe;
  }
  const Vec3 root(0.5f * (joint[kLFemur].x() + joint[kRFemur].x()), hip_y, pelvis.z());
  joint[kRoot] = joint[kLHipJoint] = joint[kRHipJoint] = joint[kLowerBack] = root;
  {
    Vec3 c;
    const int rp = b.record(rig, root, up, kRoot, "pelvis", c);
    const int rw = b.record(rig, {root.x(), hip_y + 0.04f, root.z()}, up, kLowerBack, "waist", c);
    for (int j : {static_cast<int>(kRoot), static_cast<int>(kLHipJoint), static_cast<int>(kRHipJoint)}) {
      add(rig.anchor_rings[j], rp), add(rig.anchor_rings[j], rw);
      add(rig.twist_rings[j], rp), add(rig.twist_rings[j], rw);
    }
    add(rig.anchor_rings[kLowerBack], rp), add(rig.anchor_rings[kLowerBack], rw), add(rig.twist_rings[kLowerBack], rw);
  }

  // Spine and neck: horizontal rings up the midline; the neck is the narrowest ring with the
  // shoulders (60% wider) below it and the head (20% wider) above it.
  std::vector<Vec3> spine;     // centroids every 0.005 from 0.55 up
  std::vector<float> widths;   // their left-right widths
  Vec3 c(root.x(), 0.55f, torso_z);
  for (float y = 0.55f; y < 0.985f; y += 0.005f) {
    Vec3 next;
    if (!b.ring_at({c.x(), y, c.z()}, up, next, nullptr, 0.05f))
      return Status::error("the torso has no cross-section at " + std::to_string(std::lround(100 * y)) +
                           "% of the height");
    c = next;
    spine.push_back(c);
    widths.push_back(b.last_width());
  }
  int neck = -1;
  for (size_t i = 0; i < widths.size(); ++i) {
    const float y = 0.55f + 0.005f * i;
    if (y < 0.62f || y > 0.95f) continue;
    const float below = *std::max_element(widths.begin(), widths.begin() + i + 1);
    const float above = *std::max_element(widths.begin() + i, widths.end());
    if (below > 1.6f * widths[i] && above > 1.2f * widths[i] && (neck < 0 || widths[i] < widths[neck]))
      neck = static_cast<int>(i);
  }
  if (neck < 0)
    return Status::error("no neck found between the shoulders and the head: the mesh does not look like a human");
  const float neck_y = 0.55f + 0.005f * neck;
  auto spine_at = [&](float y) {
    const int i =
        std::clamp(static_cast<int>(std::lround((y - 0.55f) / 0.005f)), 0, static_cast<int>(spine.size()) - 1);
    return Vec3(spine[i].x(), y, spine[i].z());
  };
  joint[kUpperBack] = spine_at(root.y() + 0.35f * (neck_y - root.y()));
  joint[kThorax] = spine_at(root.y() + 0.6f * (neck_y - root.y()));
  // The head joint sits at the top of the neck, behind the chin: it keeps the neck's depth.
  const float chest_width =
      widths[std::clamp(static_cast<int>(std::lround((joint[kThorax].y() - 0.55f) / 0.005f)), 0, neck)];
  joint[kLowerNeck] = spine_at(neck_y - 0.02f);
  joint[kUpperNeck] = spine_at(neck_y);
  joint[kHead] = Vec3(joint[kUpperNeck].x(), neck_y + 0.04f, joint[kUpperNeck].z());
  tip[kHead] = Vec3(joint[kHead].x(), 1.0f, joint[kHead].z());
  {
    Vec3 cc;
    const int ru = b.record(rig, joint[kUpperBack], up, kUpperBack, "upper back", cc);
    const int rt = b.record(rig, joint[kThorax], up, kThorax, "chest", cc);
    const int rn = b.record(rig, spine_at(neck_y), up, kLowerNeck, "neck", cc);
    const int rh = b.record(rig, spine_at(0.5f * (joint[kHead].y() + 1.0f)), up, kHead, "head", cc);
    add(rig.anchor_rings[kUpperBack], ru), add(rig.twist_rings[kUpperBack], ru), add(rig.twist_rings[kUpperBack], rt);
    add(rig.anchor_rings[kThorax], rt), add(rig.anchor_rings[kThorax], ru), add(rig.twist_rings[kThorax], rt);
    add(rig.anchor_rings[kLowerNeck], rn), add(rig.anchor_rings[kLowerNeck], rt), add(rig.twist_rings[kLowerNeck], rn);
    add(rig.anchor_rings[kUpperNeck], rn), add(rig.anchor_rings[kUpperNeck], rh), add(rig.twist_rings[kUpperNeck], rn);
    add(rig.anchor_rings[kHead], rh), add(rig.anchor_rings[kHead], rn), add(rig.twist_rings[kHead], rh);
    for (int j : {static_cast<int>(kLClavicle), static_cast<int>(kRClavicle)})
      add(rig.anchor_rings[j], rt), add(rig.anchor_rings[j], rn), add(rig.twist_rings[j], rt);
  }

  // Arms: along the line from a first shoulder estimate to the fingertip, rings orthogonal to the
  // upper arm and forearm; the shoulder is the first estimate moved onto the upper arm's axis.
  for (int side = 0; side < 2; ++side) {
    const float sx = side == 0 ? 1.0f : -1.0f;
    const int clavicle = side == 0 ? kLClavicle : kRClavicle, humerus = clavicle + 1, radius = humerus + 1,
              wrist = radius + 1, hand = wrist + 1;
    const Vec3 finger = q[hand_tip[side]];
    const Vec3 chest = spine_at(neck_y - kShoulderBelowNeck);
    Vec3 shoulder(chest.x() + sx * kShoulderWidth * chest_width, chest.y(), chest.z());
    Vec3 elbow = lerp(shoulder, finger, kElbowAlongArm), wr = lerp(shoulder, finger, kWristAlongArm);
    for (int pass = 0; pass < 3; ++pass) {
      const bool last = pass == 2;
      const size_t mark = rig.rings.size();
      Vec3 u40, u60, u80, e, f25, f50, f75;
      const int r40 = b.record(rig, lerp(shoulder, elbow, 0.4f), elbow - shoulder, humerus, "upper arm 40%", u40);
      const int r60 = b.record(rig, lerp(shoulder, elbow, 0.6f), elbow - shoulder, humerus, "upper arm 60%", u60);
      const int r80 = b.record(rig, lerp(shoulder, elbow, 0.8f), elbow - shoulder, humerus, "upper arm 80%", u80);
      const int re = b.record(rig, elbow, wr - shoulder, radius, "elbow", e);
      const int q25 = b.record(rig, lerp(elbow, wr, 0.25f), wr - elbow, radius, "forearm 25%", f25);
      const int q50 = b.record(rig, lerp(elbow, wr, 0.5f), wr - elbow, radius, "forearm 50%", f50);
      const int q75 = b.record(rig, lerp(elbow, wr, 0.75f), wr - elbow, radius, "forearm 75%", f75);
      if (r40 < 0 || r60 < 0 || re < 0 || q50 < 0 || q75 < 0)
        return Status::error(std::string("the ") + (side ? "right" : "left") +
                             " arm has no cross-section at the elbow");
      // Along the arm the joints keep their proportions of the path; across it they move to the axis.
      shoulder = project_on_line(shoulder, u40, u60);
      elbow = e;
      const float path = (elbow - shoulder).norm() + (wr - elbow).norm() + (finger - wr).norm();
      const float elbow_at = kElbowAlongArm * path, wrist_at = kWristAlongArm * path;
      elbow = shoulder + (elbow - shoulder).normalized() * elbow_at;
      wr = project_on_line(wr, f50, f75);
      wr = elbow + (wr - elbow).normalized() * (wrist_at - elbow_at);
      if (!last) {
        rig.rings.resize(mark);
        continue;
      }
      add(rig.anchor_rings[humerus], r40), add(rig.anchor_rings[humerus], r60);
      add(rig.twist_rings[humerus], r40), add(rig.twist_rings[humerus], r60), add(rig.twist_rings[humerus], r80);
      add(rig.anchor_rings[radius], re), add(rig.anchor_rings[radius], r80), add(rig.anchor_rings[radius], q25);
      add(rig.twist_rings[radius], q25), add(rig.twist_rings[radius], q50), add(rig.twist_rings[radius], q75);
      add(rig.anchor_rings[wrist], q50), add(rig.anchor_rings[wrist], q75), add(rig.twist_rings[wrist], q75);
    }
    const Vec3 hand_point = lerp(wr, finger, kHandAlongHand);
    Vec3 palm;
    const int rpalm = b.record(rig, lerp(wr, finger, 0.5f), finger - wr, hand, "palm", palm);
    add(rig.anchor_rings[hand], rpalm), add(rig.twist_rings[hand], rpalm);
    if (rpalm < 0)
      add(rig.anchor_rings[hand], rig.anchor_rings[wrist].back()),
          add(rig.twist_rings[hand], rig.twist_rings[wrist].back());
    joint[humerus] = shoulder;
    joint[radius] = elbow;
    joint[wrist] = wr;
    joint[hand] = hand_point;
    tip[hand] = finger;
    joint[clavicle] = lerp(joint[kThorax], joint[kLowerNeck], 0.7f) + Vec3(sx * 0.015f, 0, 0.01f);
  }

  // 5. To model space; bone tips; the CMU skeleton with offsets as rest translations.
  for (int j = 0; j < J; ++j) {
    const int child = cmu_bone_child(j);
    if (child >= 0) tip[j] = joint[child];
  }
  const float h = rig.frame.height;
  rig.joints_model.resize(J);
  rig.tips_model.resize(J);
  for (int j = 0; j < J; ++j) {
    rig.joints_model[j] = rig.frame.to_model(joint[j] * h);
    rig.tips_model[j] = rig.frame.to_model(tip[j] * h);
  }
  rig.skeleton.names = cmu_joint_names();
  rig.skeleton.parents = cmu_joint_parents();
  rig.skeleton.rest_local.assign(J, Transform{});
  for (int j = 0; j < J; ++j) {
    const int p = rig.skeleton.parents[j];
    rig.skeleton.rest_local[j].translation =
        p < 0 ? rig.joints_model[j] : Vec3(rig.joints_model[j] - rig.joints_model[p]);
  }
  for (int j = 0; j < J; ++j)
    if (rig.anchor_rings[j].empty())
      return Status::error("joint '" + rig.skeleton.names[j] + "' has no cross-section to follow");
  if (welded.shell_count > 1)
    rig.notes.push_back("the mesh has " + std::to_string(welded.shell_count) +
                        " separate shells: rigged the largest (" + std::to_string(std::lround(100 * main_share)) +
                        "% of the surface); the others take the weights of the nearest body vertex");
  if (rig.body.boundary_edges > 0)
    rig.notes.push_back("the mesh is open (" + std::to_string(rig.body.boundary_edges) + " boundary edges)");
  return rig.skeleton.validate();
}

}  // namespace rigless::autorig
