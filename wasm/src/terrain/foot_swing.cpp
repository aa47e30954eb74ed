#include "foot_swing.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "blend_math.h"

namespace rigless {

void blend_swings(const LegMotion& leg, const std::vector<ContactPhase>& phases, const std::vector<Vec3>& contact_pos,
                  const std::vector<Quat>& contact_rot, const AnkleTargetOptions& options, AnkleTargets& out) {
  const int n = static_cast<int>(leg.ankle_position.size());
  auto slow = [&](int f) { return !leg.slow.empty() && leg.slow[f]; };
  // Foot up and the blends: the input target plus a fading share of the displacement that the
  // neighbouring contacts applied at their first / last frame.
  for (size_t i = 0; i <= phases.size(); ++i) {
    const int gap_first = i == 0 ? 0 : phases[i - 1].last + 1;
    const int gap_last = i == phases.size() ? n - 1 : phases[i].first - 1;
    const int gap = gap_last - gap_first + 1;
    if (gap <= 0) continue;
    const bool has_prev = i > 0, has_next = i < phases.size();
    const int e = has_prev ? phases[i - 1].last : 0, s = has_next ? phases[i].first : 0;
    // What the next contact carried from the last is held across the gap, not blended.
    const Vec3 common = has_prev && has_next ? phases[i].carried : Vec3::Zero();
    Vec3 d_prev = has_prev ? Vec3(contact_pos[e] - leg.ankle_position[e] - common) : Vec3::Zero();
    const Vec3 d_next = has_next ? Vec3(contact_pos[s] - leg.ankle_position[s] - common) : Vec3::Zero();
    const Quat r_prev = has_prev ? Quat(contact_rot[e] * leg.ankle_rotation[e].inverse()) : Quat::Identity();
    const Quat r_next = has_next ? Quat(contact_rot[s] * leg.ankle_rotation[s].inverse()) : Quat::Identity();
    // The blends run over the frames in which the input foot moves: slow frames at either end
    // of the gap still count as the contact's (motion.h's rule), so they keep its displacement.
    int m0 = gap_first, m1 = gap_last;
    while (m0 <= gap_last && slow(m0)) ++m0;
    while (m1 >= gap_first && slow(m1)) --m1;
    if (m0 > m1) m0 = gap_first, m1 = gap_last;  // slow throughout: the contacts agree along the ground (the carry)
    const int moving = m1 - m0 + 1;
    // Slow frames right after the contact are still the contact's: the ankle stays where it left
    // it along the ground (the input's slide there is what the contact takes out), and the blend
    // out starts from there.
    const bool hold_after = has_prev && m0 > gap_first && m0 <= m1;
    if (hold_after) {
      d_prev.x() = contact_pos[e].x() - leg.ankle_position[m0 - 1].x() - common.x();
      d_prev.z() = contact_pos[e].z() - leg.ankle_position[m0 - 1].z() - common.z();
    }
    // A displacement that the blend frames would release faster than the input ankle moves (a
    // foot moved 20 cm off a step edge, released over 8 frames: 35 mm/frame over the input's
    // step, CMU 131_01 on the stairs) takes more of the swing, so the foot moves at most about
    // twice as fast as the input's (smoothstep's steepest slope is 1.5 times its mean).
    const float travel = ground_travel(leg.ankle_position, m0 - 1, m1);
    auto frames_for = [&](const Vec3& d, int blend) {
      const float release = std::hypot(d.x(), d.z()), step = travel / float(std::max(1, moving));
      const int need = step > 1e-6f ? static_cast<int>(std::ceil(1.5f * release / step)) : blend;
      return std::min(std::max(blend, need), moving);
    };
    const int n_out = has_prev ? frames_for(d_prev, options.blend_out) : 0;
    const int n_in = has_next ? frames_for(d_next, options.blend_in) : 0;
    for (int f = gap_first; f <= gap_last; ++f) {
      const float w_out = !has_prev   ? 0.0f
                          : f < m0    ? 1.0f
                          : n_out > 0 ? 1.0f - smoothstep(float(f - m0 + 1) / (n_out + 1))
                                      : 0.0f;
      const float w_in = !has_next  ? 0.0f
                         : f > m1   ? 1.0f
                         : n_in > 0 ? smoothstep(1.0f - float(m1 - f + 1) / (n_in + 1))
                                    : 0.0f;
      const float keep = (1.0f - w_in) * w_out;
      out.position[f] = leg.ankle_position[f] + common + keep * d_prev + w_in * d_next;
      if (hold_after && f < m0) {
        out.position[f].x() = contact_pos[e].x();
        out.position[f].z() = contact_pos[e].z();
      }
      // Height changes across the whole swing, so a foot climbs (or descends) a step while it
      // travels instead of in the last blend frames.
      if (has_prev && has_next) {
        const float v = smoothstep(float(f - e) / float(gap + 1));
        out.position[f].y() = leg.ankle_position[f].y() + (1.0f - v) * d_prev.y() + v * d_next.y();
      }
      const Quat r = Quat::Identity().slerp(keep, r_prev).slerp(w_in, r_next);
      out.rotation[f] = (r * leg.ankle_rotation[f]).normalized();
    }
  }
}

void keep_clear(const LegMotion& leg, const Ground& ground, const CaptureFloor& floor,
                const AnkleTargetOptions& options, AnkleTargets& out) {
  const int n = static_cast<int>(leg.ankle_position.size());
  const int P = static_cast<int>(leg.point_offset.size());
  auto point_at = [&](int k, int f, const Vec3& a, const Quat& q) -> Vec3 { return a + q * leg.point_offset[k][f]; };
  // Where the point must not go below: its clearance over the ground, or less where the input
  // itself dips below its clearance.
  // While the foot is up a point takes the highest ground within 1 cm around it: one just past
  // a riser's top edge is over the step, so the IK's last millimetres cannot put it inside.
  auto floor_of = [&](int k, int f, const Vec3& p) {
    float g = ground_y(ground, p, options.project, floor.height(p));
    if (out.pivot[f] < 0)
      for (const Vec3& d : {Vec3(0.01f, 0, 0), Vec3(-0.01f, 0, 0), Vec3(0, 0, 0.01f), Vec3(0, 0, -0.01f)})
        g = std::max(g, ground_y(ground, p + d, options.project, floor.height(p + d)));
    return g + std::min(leg.clearance[k], leg.input_height[k][f]);
  };

  // A foot in contact whose lifted points would go below their floor (turning on the spot on
  // stairs, the heel swings back over the higher tread while the ball stays on the lower one)
  // turns about its locked point, up onto it (within 45 degrees), instead of taking the locked
  // point off its spot with the lift below.
  for (int f = 0; f < n; ++f) {
    const int piv = out.pivot[f];
    if (piv < 0) continue;
    for (int round = 0; round < 3; ++round) {
      const Vec3 c = point_at(piv, f, out.position[f], out.rotation[f]);
      float worst = 1e-3f, angle = 0.0f;
      Vec3 axis = Vec3::Zero();
      for (int k = 0; k < P; ++k) {
        if (leg.down[k][f]) continue;
        const Vec3 p = point_at(k, f, out.position[f], out.rotation[f]);
        float need = floor_of(k, f, p) - p.y();
        if (k == leg.bent_toe && leg.bent_toe_ball >= 0) {
          // Only as far as the toe bend cannot raise the tip (turning up for a tip the capture
          // curls into the floor put the heel into the ground, and the lift below then raised
          // the locked ball 1.2 cm: CMU 131_01).
          const Vec3 v = p - point_at(leg.bent_toe_ball, f, out.position[f], out.rotation[f]);
          const float r = v.norm(), elev = std::atan2(v.y(), std::hypot(v.x(), v.z()));
          need -= r * (std::sin(std::min(elev + options.toe_limit, 1.5708f)) - std::sin(elev));
        }
        Vec3 d = p - c;
        d.y() = 0.0f;
        const float h = d.norm(), v = p.y() - c.y();
        if (need <= worst || h < 0.02f) continue;
        // Turning by t about the horizontal axis across d raises p to v cos t + h sin t over c.
        const float radius = std::hypot(h, v), phase = std::atan2(v, h);
        worst = need;
        angle = std::min(0.7854f, std::asin(std::clamp((v + need) / radius, -1.0f, 1.0f)) - phase);
        axis = (d / h).cross(Vec3::UnitY());
      }
      if (angle <= 1e-4f) break;
      const Quat turn(Eigen::AngleAxisf(angle, axis));
      out.position[f] = c + turn * (out.position[f] - c);
      out.rotation[f] = (turn * out.rotation[f]).normalized();
    }
  }

  // Clearance: lift the ankle where a point would go below its floor. While the foot is up the
  // lifts are dilated and box-averaged over the blend window within the swing, and faded in
  // from each contact, so they ramp in and out without reaching into a contact; every frame
  // still gets at least its own lift.
  std::vector<float> lift(n, 0.0f);
  for (int f = 0; f < n; ++f)
    for (int k = 0; k < P; ++k) {
      if (k == leg.bent_toe && out.pivot[f] >= 0) continue;  // on a planted foot the toe bend places or raises it
      const Vec3 p = point_at(k, f, out.position[f], out.rotation[f]);
      const float extra = out.pivot[f] < 0 ? options.clearance : 0.0f;
      lift[f] = std::max(lift[f], floor_of(k, f, p) + extra - p.y());
    }
  const int r = std::max(1, std::max(options.blend_in, options.blend_out) / 2);
  auto swing_window = [&](int f, int& lo, int& hi) {
    lo = f, hi = f;
    while (lo > std::max(0, f - r) && out.pivot[lo - 1] < 0) --lo;
    while (hi < std::min(n - 1, f + r) && out.pivot[hi + 1] < 0) ++hi;
  };
  std::vector<float> dilated(lift), smooth(lift);
  for (int f = 0; f < n; ++f) {
    if (out.pivot[f] >= 0) continue;
    int lo, hi;
    swing_window(f, lo, hi);
    for (int i = lo; i <= hi; ++i) dilated[f] = std::max(dilated[f], lift[i]);
  }
  std::vector<int> to_contact(n, n);  // frames to the nearest contact frame
  for (int f = 0, last = -n; f < n; ++f) {
    if (out.pivot[f] >= 0) last = f;
    to_contact[f] = f - last;
  }
  for (int f = n - 1, next = 2 * n; f >= 0; --f) {
    if (out.pivot[f] >= 0) next = f;
    to_contact[f] = std::min(to_contact[f], next - f);
  }
  for (int f = 0; f < n; ++f) {
    if (out.pivot[f] >= 0) continue;
    int lo, hi;
    swing_window(f, lo, hi);
    float sum = 0.0f;
    for (int i = lo; i <= hi; ++i) sum += dilated[i];
    smooth[f] = std::max(sum / (hi - lo + 1) * smoothstep(float(to_contact[f]) / float(r + 1)), lift[f]);
  }
  for (int f = 0; f < n; ++f) out.position[f].y() += smooth[f];
}

}  // namespace rigless
