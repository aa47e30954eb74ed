// Unit tests of the foot stages of the terrain adaptation (wasm/src/terrain), each checking the
// invariant its stage keeps, on generated feet and grounds:
//   terrain_stages_test          exit 0 and a last line "terrain_stages_test: ok N checks"
// Run by tests/unit/terrain_stages.test.mjs after `make -C wasm native`.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "ground/presets.h"
#include "terrain/ankle_targets.h"
#include "terrain/capture_floor.h"
#include "terrain/contact_fit.h"
#include "terrain/contact_locks.h"
#include "terrain/foot_plane.h"
#include "terrain/step_clear.h"

using namespace rigless;

static int checks = 0, failures = 0;
static void check(bool ok, const std::string& what) {
  ++checks;
  if (!ok) ++failures, std::printf("FAIL %s\n", what.c_str());
}
static void near(float a, float b, float tol, const std::string& what) {
  check(std::fabs(a - b) <= tol, what + ": " + std::to_string(a) + " vs " + std::to_string(b));
}

static Ground preset_ground(const GroundPreset& p) {
  Mesh m;
  Ground g;
  if (!make_preset_ground(p, m) || !make_ground({m}, "test ground", g))
    std::printf("FAIL cannot make %s\n", p.kind.c_str());
  return g;
}

// A flat foot of three points (heel, ball, toe) walking along +z at `speed` m/frame, each
// point's `down` pattern given as a string of '1'/'0' per frame, ankle 8 cm over the floor.
static LegMotion walking_foot(const std::vector<std::string>& down, float speed, float yaw = 0.0f) {
  LegMotion leg;
  const int n = static_cast<int>(down[0].size());
  const std::vector<Vec3> offsets = {{0, -0.08f, -0.05f}, {0, -0.08f, 0.10f}, {0, -0.08f, 0.16f}};
  for (int f = 0; f < n; ++f) {
    leg.ankle_position.push_back(Vec3(0, 0.08f, speed * f));
    leg.ankle_rotation.push_back(Quat(Eigen::AngleAxisf(yaw * f, Vec3::UnitY())));
  }
  for (size_t k = 0; k < down.size(); ++k) {
    leg.point_offset.push_back(std::vector<Vec3>(n, offsets[k]));
    std::vector<uint8_t> d(n);
    for (int f = 0; f < n; ++f) d[f] = down[k][f] == '1';
    leg.down.push_back(d);
    leg.clearance.push_back(0.0f);
    leg.input_height.push_back(std::vector<float>(n, 0.0f));
  }
  return leg;
}

static void test_phases_and_locks() {
  const LegMotion leg = walking_foot({"0011110000111", "0000111100011", "0000011100000"}, 0.0f);
  const std::vector<ContactPhase> phases = contact_phases(leg);
  check(phases.size() == 2, "two contact phases");
  if (phases.size() == 2) {
    check(phases[0].first == 2 && phases[0].last == 7, "phase 0 spans the union of its points' runs");
    check(phases[1].first == 10 && phases[1].last == 12, "phase 1 runs to the clip's end");
    const std::vector<Lock> locks = phase_locks(leg, phases[0]);
    check(locks.size() == 3, "one lock per point run");
    for (size_t i = 1; i < locks.size(); ++i)
      check(locks[i - 1].first <= locks[i].first, "locks ordered by touch-down");
  }
  const Lock l{0, 10, 20, Vec3::Zero(), {}};
  check(lock_weight(l, 15, 4) > lock_weight(l, 10, 4), "a lock weighs more mid-run than at touch-down");
  near(lock_weight(l, 15, 4), 1.0f + 1e-3f, 1e-6f, "a settled lock weighs 1");
}

// A lock holds its point where the input holds it (slow) and glides with the input where the
// input moves it on, along the ground; another point held with it holds it too.
static void test_glides() {
  LegMotion leg = walking_foot({"1111111111", "0000011111"}, 0.01f);
  leg.point_slow = {std::vector<uint8_t>{1, 1, 1, 1, 0, 0, 0, 0, 0, 0}, std::vector<uint8_t>(10, 0)};
  std::vector<Lock> locks = phase_locks(leg, contact_phases(leg)[0]);
  const float c = std::cos(0.2f), s = std::sin(0.2f);
  add_glides(leg, Vec3(0, c, -s), locks);  // ground rising along +z
  const Lock& heel = locks[0];
  near(heel.glide_at(3).norm(), 0.0f, 0.0f, "slow frames: the lock holds");
  near(heel.glide_at(4).z(), 0.01f, 1e-6f, "a fast step glides as far as the input moves");
  near(heel.glide_at(4).y(), 0.01f * s / c, 1e-6f, "the glide runs along the ground");
  near(heel.glide_at(9).z(), 0.06f, 1e-6f, "fast frames glide on");
  leg.point_slow[1].assign(10, 1);
  locks = phase_locks(leg, contact_phases(leg)[0]);
  add_glides(leg, Vec3::UnitY(), locks);
  near(locks[0].glide_at(5).z(), 0.02f, 1e-6f, "glides while no other held point is down");
  near(locks[0].glide_at(9).z(), 0.02f, 1e-6f, "a held point down with it holds it");
  near(locks[0].on(9).z(), locks[0].at.z() + 0.02f, 1e-6f, "on() is the spot plus the glide");
}

static void test_carried_displacement() {
  LegMotion leg = walking_foot({"1100000011"}, 0.01f);
  const ContactPhase a{0, 1}, b{8, 9};
  std::vector<Vec3> pos(leg.ankle_position);
  pos[1] += Vec3(0.5f, 0.02f, 0);  // 50 cm sideways: more than the 7 cm the ankle travels in the swing
  const Vec3 c = carried_displacement(leg, a, b, pos);
  near(c.norm(), 0.5f - 0.07f, 1e-4f, "a short swing releases as much as the ankle travels");
  near(c.y(), 0.0f, 0.0f, "the carry lies along the ground");
  pos[1] = leg.ankle_position[1] + Vec3(0.03f, 0, 0);
  near(carried_displacement(leg, a, b, pos).norm(), 0.0f, 0.0f, "a swing long enough releases everything");
}

static void test_foot_plane() {
  const Vec3 along(0, 0, 1), side = along.cross(Vec3::UnitY()), centre(0, 0, 0);
  const std::vector<Vec3> pts = {{0, 0, -0.1f}, {0, 0, 0.1f}, {0.04f, 0, 0.1f}};
  const std::vector<float> w(3, 1.0f);
  const Vec3 none = foot_plane_fit(pts, {0, 0, 0}, w, centre, along, side);
  check(none.norm() < 1e-6f, "points on their heights: no tilt, no lift");
  const float pitch = 0.05f;  // heights of a plane rising 5 cm per metre along the foot
  const Vec3 x = foot_plane_fit(pts, {-0.1f * pitch, 0.1f * pitch, 0.1f * pitch}, w, centre, along, side);
  near(x.x(), pitch, 1e-3f, "the fit recovers the plane's pitch");
  Vec3 ankle(0, 0.08f, 0);
  Quat q = Quat::Identity();
  turn_foot(x, centre, along, side, ankle, q);
  const Vec3 toe = ankle + q * (pts[1] - Vec3(0, 0.08f, 0));
  near(toe.y(), 0.1f * pitch, 2e-4f, "turning by the fitted pitch puts a point on its height");
  const Vec3 one = foot_plane_fit({pts[0]}, {0.03f}, {1.0f}, pts[0], along, side);
  near(one.x(), 0.0f, 1e-3f, "one point down leaves the pitch");
  near(one.z(), 0.03f, 1e-4f, "one point down is lifted onto its height");
}

static void test_step_clear() {
  GroundPreset stairs;
  stairs.kind = "stairs";
  stairs.origin = Vec3(0, 0, 0.2f);  // first riser 20 cm ahead of the ankle
  const Ground g = preset_ground(stairs);
  const CaptureFloor floor;
  // The foot stands with its heel on the floor (z = -0.05) and its toe over the first tread (z = 0.21).
  LegMotion leg = walking_foot({"11111", "11111", "11111"}, 0.0f);
  for (auto& o : leg.point_offset) o.assign(5, o[0]);
  leg.point_offset[2].assign(5, Vec3(0, -0.08f, 0.21f));
  const ContactPhase ph{0, 4};
  const std::vector<Lock> locks = phase_locks(leg, ph);
  const Vec3 s = step_clear_shift(leg, locks, 0, 4, Quat::Identity(), Vec3::Zero(), g, floor, ProjectOptions());
  check(s.norm() > 0.0f && s.norm() <= 0.30f, "a foot across a riser is moved, by at most 30 cm");
  const float toe_z = 0.21f + s.z(), heel_z = -0.05f + s.z();
  check((toe_z < 0.2f - 0.015f && heel_z < 0.2f) || heel_z > 0.2f + 0.015f,
        "after the shift the foot stands on one tread");
  GroundPreset flat;
  const Ground fg = preset_ground(flat);
  const Vec3 none = step_clear_shift(leg, locks, 0, 4, Quat::Identity(), Vec3::Zero(), fg, floor, ProjectOptions());
  check(none.norm() == 0.0f, "on flat ground the foot is not moved");
}

static void test_contact_fit() {
  // The input foot turns about the vertical while planted on heel and ball: the fit keeps both on their locks.
  LegMotion leg = walking_foot({"1111111111", "1111111111"}, 0.002f, 0.02f);
  const ContactPhase ph{0, 9};
  std::vector<Lock> locks = phase_locks(leg, ph);
  for (Lock& l : locks) l.at = leg.ankle_position[0] + leg.ankle_rotation[0] * leg.point_offset[l.point][0];
  std::vector<int> pivot(10, -1);
  const ContactFit fit(leg, locks, 4, pivot);
  float worst = 0.0f;
  for (int f = 0; f < 10; ++f) {
    Vec3 a = leg.ankle_position[f], c;
    Quat q = leg.ankle_rotation[f];
    check(fit.fit(f, q, locks.size(), a, c), "a planted frame fits");
    for (const Lock& l : locks) worst = std::max(worst, (a + q * leg.point_offset[l.point][f] - l.at).norm());
  }
  check(worst < 1e-5f,
        "a rigid foot turning and sliding in the input stays on its locks (" + std::to_string(worst) + " m)");
  check(pivot[5] >= 0, "planted frames name their pivot");
}

static void test_no_slide_on_flat() {
  // A sliding input foot (1 cm/frame) planted over 12 frames on flat ground: every locked point
  // stays on its spot while it is down, and frames outside the contact keep the input.
  LegMotion leg = walking_foot({"0001111111111110000", "0000011111111111100", "0000000111111111110"}, 0.01f);
  GroundPreset flat;
  const Ground g = preset_ground(flat);
  AnkleTargetOptions o;
  o.blend_in = o.blend_out = 2;
  AnkleTargets t;
  ankle_targets(leg, g, CaptureFloor(), o, t);
  float drift = 0.0f, depth = 0.0f;
  for (size_t k = 0; k < leg.down.size(); ++k) {
    Vec3 spot;
    bool have = false;
    for (int f = 0; f < 19; ++f) {
      const Vec3 p = t.position[f] + t.rotation[f] * leg.point_offset[k][f];
      depth = std::max(depth, -p.y());
      if (!leg.down[k][f]) {
        have = false;
        continue;
      }
      // The weight of a lock grows from its touch-down: measure once it has settled.
      if (!have) spot = p, have = true;
      else drift = std::max(drift, std::hypot(p.x() - spot.x(), p.z() - spot.z()));
    }
  }
  check(drift < 0.005f, "no locked point slides more than 5 mm (" + std::to_string(drift) + " m)");
  check(depth < 1e-4f, "no foot point under the ground (" + std::to_string(depth) + " m)");
  // The heel comes down alone (frames 3..14): it is held at the middle of the input's slide.
  const Vec3 heel = t.position[9] + t.rotation[9] * leg.point_offset[0][9];
  const float start = leg.ankle_position[3].z() - 0.05f, end = leg.ankle_position[14].z() - 0.05f;
  near(heel.z(), 0.5f * (start + end), 0.01f, "a sliding point down alone is held at the middle of its slide");
}

// Two feet stepping along a path over a capture floor that rises 1.5 % along it (as CMU's does),
// 120 fps: each foot stands 30 frames, then swings 30 frames 1.4 m ahead.
static std::vector<std::vector<Vec3>> stepping_feet(const Vec3& start, const Vec3& along) {
  const Vec3 side = Vec3::UnitY().cross(along);
  std::vector<std::vector<Vec3>> tracks(2);
  for (int k = 0; k < 2; ++k)
    for (int f = 0; f < 240; ++f) {
      const int step = (f + 30 * k) / 60, in_step = (f + 30 * k) % 60;
      const float s = 1.4f * step + (in_step < 30 ? 0.0f : 1.4f * (in_step - 30) / 30.0f) - 0.7f * k;
      const float lift = in_step < 30 ? 0.0f : 0.1f * std::sin(3.14159265f * (in_step - 30) / 30.0f);
      const Vec3 p = start + along * s + side * (k ? 0.1f : -0.1f);
      tracks[k].push_back(p + Vec3(0, 0.015f * s + 0.04f + lift, 0));
    }
  return tracks;
}

// The fitted floor belongs to the clip, not to where the clip stands: the same steps moved 25 m
// away (a crowd agent) keep their floor under them and their clearances (the floor once pivoted
// on the model origin there, 0.58 m off, and the agent's feet drifted 0.38 m).
static void test_capture_floor_moves_with_clip() {
  const Vec3 along = Vec3(-1, 0, 0.05f).normalized();
  CaptureFloor near_floor, far_floor;
  std::vector<float> near_clear, far_clear;
  const auto near_tracks = stepping_feet(Vec3(0, 0, 0), along);
  const auto far_tracks = stepping_feet(Vec3(-11, 0, 24.6f), along);
  check(fit_capture_floor(near_tracks, 0, 120, 0.15f, FloorLevel::file, 0, near_floor, near_clear).ok,
        "capture floor fits near the origin");
  check(fit_capture_floor(far_tracks, 0, 120, 0.15f, FloorLevel::file, 0, far_floor, far_clear).ok,
        "capture floor fits 25 m away");
  near(far_floor.slope_x, near_floor.slope_x, 1e-4f, "moved steps: same rise along x");
  near(far_floor.slope_z, near_floor.slope_z, 1e-4f, "moved steps: same rise along z");
  for (int k = 0; k < 2; ++k) {
    near(far_clear[k], near_clear[k], 1e-4f, "moved steps: same clearance of foot " + std::to_string(k));
    for (int f : {0, 100, 239})
      near(far_floor.height(far_tracks[k][f]), near_floor.height(near_tracks[k][f]), 1e-3f,
           "moved steps: the floor under foot " + std::to_string(k) + " on frame " + std::to_string(f));
  }
}

// A lattice ground (bumps preset, height field) answers a vertical cast from its cell as the tree
// does: the same hits, points and normals, on random points and on the lattice's own lines.
static void test_lattice_casts_match_tree() {
  GroundPreset bumps;
  bumps.kind = "bumps", bumps.extent = 6, bumps.amplitude = 0.05f, bumps.wavelength = 1, bumps.spacing = 0.1f;
  GroundPreset turned = bumps;
  turned.heading = 0.3f, turned.origin = Vec3(2, 0.1f, -3);
  Ground hf;
  std::vector<float> heights(41 * 31);
  for (size_t i = 0; i < heights.size(); ++i) heights[i] = 0.2f * std::sin(0.37f * i);
  check(static_cast<bool>(make_height_field_ground(heights, 41, 31, -2, -1.5f, 0.1f, 0.1f, hf)), "height field made");
  GroundPreset stairs;
  stairs.kind = "stairs";
  check(!preset_ground(stairs).lattice.valid, "stairs are not a lattice");
  GroundPreset large = bumps;  // the crowd benchmark's: 561 x 561 vertices, steps rounded near 28 m
  large.extent = 28;
  check(preset_ground(large).lattice.valid, "the crowd's 627k-triangle bumps are a lattice");
  const std::vector<std::pair<std::string, Ground>> grounds = {
      {"bumps", preset_ground(bumps)}, {"turned bumps", preset_ground(turned)}, {"height field", hf}};
  uint32_t seed = 11;
  auto rand01 = [&]() { return ((seed = seed * 1664525u + 1013904223u) >> 8) / 16777216.0f; };
  for (const auto& [name, g] : grounds) {
    check(g.lattice.valid, name + ": found as a lattice");
    Ground tree_only = g;
    tree_only.lattice.valid = false;
    int hits = 0, same = 0, n = 0;
    for (int i = 0; i < 3000; ++i, ++n) {
      // Random points, and points on lattice lines (0.1 m steps) where two cells meet.
      Vec3 p(-6.5f + 13 * rand01(), 0.5f * rand01(), -6.5f + 13 * rand01());
      if (i % 3 == 0) p.x() = std::round(p.x() * 10) / 10;
      const GroundHit a = project_to_ground(g, p, ProjectOptions{});
      const GroundHit b = project_to_ground(tree_only, p, ProjectOptions{});
      hits += a.hit;
      same +=
          a.hit == b.hit && (!a.hit || ((a.point - b.point).norm() < 1e-6f && (a.normal - b.normal).norm() < 1e-5f));
    }
    check(hits > 0, name + ": some casts hit");
    check(same == n,
          name + ": lattice casts as the tree's (" + std::to_string(same) + " of " + std::to_string(n) + ")");
  }
}

int main() {
  test_phases_and_locks();
  test_glides();
  test_carried_displacement();
  test_foot_plane();
  test_step_clear();
  test_contact_fit();
  test_no_slide_on_flat();
  test_capture_floor_moves_with_clip();
  test_lattice_casts_match_tree();
  if (failures) {
    std::printf("terrain_stages_test: %d of %d checks failed\n", failures, checks);
    return 1;
  }
  std::printf("terrain_stages_test: ok %d checks\n", checks);
  return 0;
}
