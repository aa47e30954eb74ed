#include "contacts.h"

#include <algorithm>

#include "motion.h"

namespace rigless {

void detect_contacts(const std::vector<std::vector<Vec3>>& tracks, const std::vector<std::vector<float>>& heights,
                     int first, float fps, const ContactOptions& options, const std::vector<ContactTag>& tags,
                     std::vector<std::vector<uint8_t>>& out_down) {
  const int P = static_cast<int>(tracks.size());
  out_down.assign(P, {});
  const int half = std::max(0, options.median_window / 2);
  for (int k = 0; k < P; ++k) {
    const int n = static_cast<int>(tracks[k].size());
    const std::vector<float> speed = track_speed(tracks[k], fps, first, false);
    std::vector<uint8_t> raw(n, 0);
    for (int f = first; f < n; ++f)
      raw[f] = speed[f] < options.speed_threshold && heights[k][f] < options.height_threshold;
    // Median of 0/1 values over the window = majority vote (window clipped at the ends).
    std::vector<uint8_t>& down = out_down[k];
    down.assign(n, 0);
    for (int f = first; f < n; ++f) {
      const int a = std::max(first, f - half), b = std::min(n - 1, f + half);
      int ones = 0;
      for (int i = a; i <= b; ++i) ones += raw[i];
      down[f] = 2 * ones > b - a + 1;
    }
    for (const ContactRange& r : contact_ranges(down)) {
      int lo = r.first;
      for (int f = r.first; f <= r.last; ++f)
        if (heights[k][f] < heights[k][lo]) lo = f;
      if (heights[k][lo] > options.settle_height) {  // never settles on its clearance: not down
        std::fill(down.begin() + r.first, down.begin() + r.last + 1, 0);
        continue;
      }
      int a = r.first, b = r.last;
      while (a < lo && heights[k][a] > options.settle_height) down[a++] = 0;
      while (b > lo && heights[k][b] > options.settle_height) down[b--] = 0;
      // Trimmed shorter than the median filter lets a run be, and under 25 ms: a flicker, not a
      // step (a heel down for 2 frames at 120 fps while CMU 131_01 turns on its ball jumped the
      // foot 4.5 mm). At 24 fps 2 frames are a real step (the Fox's).
      if (b - a + 1 < half + 1 && (b - a + 1) < 0.025f * fps) std::fill(down.begin() + a, down.begin() + b + 1, 0);
    }
  }
  for (const ContactTag& t : tags) {
    if (t.point < 0 || t.point >= P) continue;
    std::vector<uint8_t>& down = out_down[t.point];
    for (int f = std::max(0, t.first); f <= std::min(t.last, static_cast<int>(down.size()) - 1); ++f) down[f] = t.down;
  }
}

std::vector<ContactRange> contact_ranges(const std::vector<uint8_t>& down) {
  std::vector<ContactRange> out;
  for (int f = 0; f < static_cast<int>(down.size()); ++f) {
    if (!down[f]) continue;
    if (!out.empty() && out.back().last == f - 1) out.back().last = f;
    else out.push_back({f, f});
  }
  return out;
}

}  // namespace rigless
