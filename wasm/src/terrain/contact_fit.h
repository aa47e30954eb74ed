// Foot down along the ground (§4.1.3, the locked foot): the planted foot is the rigid fit (a
// turn about the vertical and a shift) of its locked points onto their locks, so a foot that
// turns in the input stays planted, and a single point down is held exactly.
#pragma once
#include <vector>

#include "contact_locks.h"

namespace rigless {

class ContactFit {
 public:
  // The turn about the vertical the locks last asked for, kept while one point down leaves it free.
  struct HeldTurn {
    Quat turn = Quat::Identity();
    int frame = 0;  // the last frame whose locks fixed the turn
  };

  // `pivot` (#frames) gets, on each fitted frame, the point whose lock weighs most.
  ContactFit(const LegMotion& leg, const std::vector<Lock>& locks, int blend, std::vector<int>& pivot)
      : leg_(leg), locks_(locks), blend_(blend), pivot_(pivot) {}

  // Fits the ankle pose (a, q: the input's on entry) on frame f onto the first `count` locks
  // (those placed so far); `centre` gets their weighted mean. With `held`, one point down fades
  // out the turn held from the frames before; without it, one point leaves the turn as it is.
  // False when no lock is down on f.
  bool fit(int f, Quat& q, size_t count, Vec3& a, Vec3& centre, HeldTurn* held = nullptr) const;

  // The largest and second largest weights of the rigid (not the bent toe's) locks down on f.
  void rigid_weights(int f, size_t count, float& w1, float& w2) const;

 private:
  // How the bent toe's tip enters the fit on one frame.
  struct ToeState {
    float w1 = 0.0f, w2 = 0.0f;      // rigid_weights
    float hold = 0.0f;               // toe_hold
    const Lock* ball_lock = nullptr;  // the ball's lock while down (and over the blend after)
    float reach_share = 0.0f;        // how far the tip's reach follows the ball's lock
  };
  ToeState toe_state(int f, size_t count) const;
  float toe_hold(int f, size_t count) const;
  float fit_weight(const Lock& l, int f, const ToeState& t) const;
  Vec3 point_offset(const Lock& l, int f, const Quat& q, const ToeState& t) const;
  void turn_about_vertical(int f, size_t count, const ToeState& t, const Vec3& centre, float wsum, Quat& q, Vec3& a,
                           HeldTurn* held) const;

  const LegMotion& leg_;
  const std::vector<Lock>& locks_;
  int blend_;
  std::vector<int>& pivot_;
};

}  // namespace rigless
