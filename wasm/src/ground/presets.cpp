#include "presets.h"

#include <cmath>
#include <utility>
#include <vector>

namespace rigless {
namespace {

// Extrudes a height profile (s, h) across the heading: consecutive points with equal s make a
// vertical riser.
void extrude_profile(const GroundPreset& p, const std::vector<std::pair<float, float>>& profile, Mesh& out) {
  const Vec3 along(std::sin(p.heading), 0, std::cos(p.heading));
  const Vec3 across(along.z(), 0, -along.x());
  for (const auto& [s, h] : profile) {
    const Vec3 c = p.origin + along * s + Vec3(0, h, 0);
    out.positions.push_back(c - across * p.extent);
    out.positions.push_back(c + across * p.extent);
  }
  for (uint32_t i = 0; i + 1 < profile.size(); ++i) {
    const uint32_t a = 2 * i, b = a + 1, c = a + 2, d = a + 3;
    out.triangles.push_back({a, b, c});
    out.triangles.push_back({b, d, c});
  }
}

}  // namespace

Status make_preset_ground(const GroundPreset& p, Mesh& out) {
  out = Mesh{};
  out.name = p.kind;
  if (!p.origin.allFinite() || !std::isfinite(p.heading))
    return Status::error("ground preset: origin and heading must be finite");
  if (!(p.extent > 0.0f) || p.extent > 1e4f) return Status::error("ground preset: extent must be in (0, 10000] m");
  const float e = p.extent;
  if (p.kind == "flat") {
    extrude_profile(p, {{-e, 0.0f}, {e, 0.0f}}, out);
  } else if (p.kind == "stairs") {
    if (!(p.tread > 0.0f) || !std::isfinite(p.riser) || p.count < 1 || p.count > 1000)
      return Status::error("ground preset stairs: need tread > 0, a finite riser and 1..1000 steps");
    std::vector<std::pair<float, float>> profile{{-e, 0.0f}, {0.0f, 0.0f}};
    for (int i = 1; i <= p.count; ++i) {
      const float s = (i - 1) * p.tread;
      profile.push_back({s, i * p.riser});
      profile.push_back({s + p.tread, i * p.riser});
    }
    profile.back().first = std::max(profile.back().first, e);
    extrude_profile(p, profile, out);
  } else if (p.kind == "slope") {
    if (!(std::fabs(p.slope_degrees) < 80.0f) || !(p.slope_length > 0.0f))
      return Status::error("ground preset slope: need |angle| < 80 degrees and a positive length");
    const float top = p.slope_length * std::tan(p.slope_degrees * static_cast<float>(M_PI) / 180.0f);
    extrude_profile(p, {{-e, 0.0f}, {0.0f, 0.0f}, {p.slope_length, top}, {std::max(e, p.slope_length + 1), top}}, out);
  } else if (p.kind == "bumps") {
    if (!(p.wavelength > 0.0f) || !std::isfinite(p.amplitude) || !(p.spacing >= 0.01f))
      return Status::error("ground preset bumps: need a positive wavelength, a finite amplitude and spacing >= 0.01 m");
    const int n = static_cast<int>(std::ceil(2 * e / p.spacing)) + 1;
    if (static_cast<long>(n) * n > 4'000'000)
      return Status::error("ground preset bumps: too many vertices (raise spacing)");
    const float k = 2.0f * static_cast<float>(M_PI) / p.wavelength;
    const Vec3 along(std::sin(p.heading), 0, std::cos(p.heading));
    const Vec3 across(along.z(), 0, -along.x());
    for (int iz = 0; iz < n; ++iz)
      for (int ix = 0; ix < n; ++ix) {
        const float s = -e + iz * p.spacing, w = -e + ix * p.spacing;
        const float h = s < 0.0f ? 0.0f : p.amplitude * std::sin(k * s) * std::cos(k * w);
        out.positions.push_back(p.origin + along * s + across * w + Vec3(0, h, 0));
      }
    for (int iz = 0; iz + 1 < n; ++iz)
      for (int ix = 0; ix + 1 < n; ++ix) {
        const uint32_t a = iz * n + ix, b = a + 1, c = a + n, d = c + 1;
        out.triangles.push_back({a, b, c});
        out.triangles.push_back({b, d, c});
      }
  } else {
    return Status::error("ground preset: unknown kind '" + p.kind + "' (expected flat, stairs, slope or bumps)");
  }
  return Status::success();
}

}  // namespace rigless
