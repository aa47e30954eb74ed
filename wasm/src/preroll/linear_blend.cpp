#include "linear_blend.h"

#include <algorithm>

namespace rigless::preroll {

int key_segment(const std::vector<double>& key_times, double u, double& t) {
  const int last = static_cast<int>(key_times.size()) - 2;
  int k = 0;
  while (k < last && u >= key_times[k + 1]) ++k;
  t = std::clamp((u - key_times[k]) / (key_times[k + 1] - key_times[k]), 0.0, 1.0);
  return k;
}

void linear_blend(const std::vector<Vertices>& keys, const std::vector<double>& key_times, double u, Vertices& X) {
  double t = 0.0;
  const int k = key_segment(key_times, u, t);
  X = (1.0 - t) * keys[k] + t * keys[k + 1];
}

}  // namespace rigless::preroll
