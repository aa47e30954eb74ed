// Critically damped springs, after Daniel Holden, "Spring-It-On: The Game Developer's
// Spring-Roll-Call" (theorangeduck.com, 2021): exact integration, so the result does not
// depend on the frame rate beyond sampling.
#pragma once
#include <cmath>
#include <vector>

namespace rigless {

// Damping that halves the distance to the goal every `halflife` seconds: 4 ln 2 / halflife.
inline float halflife_to_damping(float halflife) { return (4.0f * 0.69314718056f) / (halflife + 1e-5f); }

// One exact step of a critically damped spring of position x, velocity v towards x_goal.
inline void simple_spring_damper_exact(float& x, float& v, float x_goal, float halflife, float dt) {
  const float y = halflife_to_damping(halflife) / 2.0f;
  const float j0 = x - x_goal;
  const float j1 = v + j0 * y;
  const float eydt = std::exp(-y * dt);
  x = eydt * (j0 + j1 * dt) + x_goal;
  v = eydt * (v - j1 * y * dt);
}

// Filters a signal (#n samples, dt apart) by running the spring over it forwards and then
// backwards over the result, so the output has no lag (zero phase) and starts and ends at rest
// on the input. halflife <= 0 copies the signal.
inline void spring_filter(const std::vector<float>& in, float halflife, float dt, std::vector<float>& out) {
  out = in;
  if (!(halflife > 0.0f) || in.empty()) return;
  float x = in.front(), v = 0.0f;
  for (size_t i = 0; i < in.size(); ++i) {
    simple_spring_damper_exact(x, v, in[i], halflife, dt);
    out[i] = x;
  }
  x = out.back();
  v = 0.0f;
  for (size_t i = in.size(); i-- > 0;) {
    simple_spring_damper_exact(x, v, out[i], halflife, dt);
    out[i] = x;
  }
}

}  // namespace rigless
