// The foot plane (§4.1.3, rolling by the rotation between the foot planes): the tilt that puts a
// planted foot's down points on their heights, and the turn that applies it.
#pragma once
#include <vector>

#include "../core/transform.h"

namespace rigless {

// The pitch (about the foot's side axis) and roll (about its length) that bring every down
// point k, at points[k] now, to heights[k], as a least-squares fit (weights[k]) with the held
// height change `lift`; roll is damped towards roll_to where the points lie nearly on one line,
// and one point leaves the pitch as it is. Returns (pitch, roll, lift).
Vec3 foot_plane_fit(const std::vector<Vec3>& points, const std::vector<float>& heights,
                    const std::vector<float>& weights, const Vec3& centre, const Vec3& along, const Vec3& side,
                    float roll_to = 0.0f);

// Turns a foot pose (ankle, q) by pitch and roll about `centre` (side = along x up), so that to
// first order a point's height changes by pitch * its offset along the foot + roll * its offset
// to the side.
void turn_foot(const Vec3& pitch_roll, const Vec3& centre, const Vec3& along, const Vec3& side, Vec3& ankle, Quat& q);

}  // namespace rigless
