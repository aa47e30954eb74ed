// Foot down, height and tilt (§4.1.3, rolling about the contact joint): after the rigid fit along
// the ground (contact_fit.h), the planted foot is tilted onto the plane of its down points at
// their clearances, frame by frame, and points touching down are locked where the tilted foot
// puts them.
#pragma once
#include <vector>

#include "contact_fit.h"

namespace rigless {

class FootSettle {
 public:
  // `first_analysed`: a lock down on or before it was settled before the clip starts.
  FootSettle(const LegMotion& leg, std::vector<Lock>& locks, const ContactFit& fit, int blend, int first_analysed,
             const Ground& ground, const CaptureFloor& floor, const ProjectOptions& project)
      : leg_(leg),
        locks_(locks),
        fit_(fit),
        blend_(blend),
        first_(first_analysed),
        ground_(ground),
        floor_(floor),
        project_(project) {}

  // Settles the ankle pose (a, q) of frame f; frames go in order through one contact phase.
  void settle(int f, Vec3& a, Quat& q);

 private:
  struct FitPoints {
    std::vector<Vec3> points;
    std::vector<float> heights, weights;
    std::vector<std::pair<const Lock*, float>> ramps;  // a lock about to touch down, share of its target
  };
  Vec3 point_at(const Lock& l, int f, const Vec3& a, const Quat& q) const;
  bool in_fit(const Lock& l, int f) const;
  bool toe_out(const Lock& l) const;
  void update_toe_share(int f);
  FitPoints gather(int f, const Vec3& a, const Quat& q) const;
  float roll_back(const Quat& q) const;
  float ramp_correction(const Lock& l, const Lock* down, float free, int f, const Quat& q_free) const;
  Vec3 tilt_onto_plane(int f, Vec3& a, Quat& q, Vec3& c, const Vec3& along, const Vec3& side, FitPoints& fp);
  void hand_back_to_tip(int f, Vec3& a, const Quat& q);
  void relock(int f, const Vec3& a, const Quat& q, const Vec3& side);
  void refit(int f, Vec3& a, Quat& q, Vec3& c) const;

  const LegMotion& leg_;
  std::vector<Lock>& locks_;
  const ContactFit& fit_;
  int blend_, first_;
  const Ground& ground_;
  const CaptureFloor& floor_;
  const ProjectOptions& project_;

  // Per frame: how many rigid points are down and how far the newest has settled.
  int others_ = 0;
  bool release_ = false;  // one rigid point down while the foot has a bent toe: the toe is out
  // Kept across frames:
  Vec3 held_ = Vec3::Zero();      // (pitch, roll) correction on the last frame with 2+ points down
  bool has_held_ = false;
  Vec3 side_ref_ = Vec3::Zero();  // the foot's side axis when heel and ball were both down, foot frame
  float toe_share_ = 1.0f;        // the bent toe's weight in the fit: once out, out while others are down
  const Lock* last_alone_ = nullptr;  // the rigid point that last held the foot alone, the toe released
};

}  // namespace rigless
