#include "preroll_sequence.h"

#include <algorithm>
#include <chrono>

#include "area_deviation.h"

namespace rigless::preroll {

void evaluate_sequence(const PrerollJob& job, PrerollMethod method, PrerollSequence& out, bool check_intersections) {
  const int n = job.timing.frames;
  out.frames.assign(static_cast<size_t>(n) + 1, Vertices());
  out.measures.assign(static_cast<size_t>(n) + 1, FrameMeasures());
  double seconds = 0.0;
  std::vector<double> pooled;
  out.volume_deviation_max = 0.0;
  out.self_intersections.clear();
  Eigen::VectorXd dev;
  for (int f = 0; f <= n; ++f) {
    const auto start = std::chrono::steady_clock::now();
    job.frame(f, method, out.frames[f]);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.measures[f] = job.measure(f, out.frames[f], &dev);
    const std::vector<int>& given = job.given_key_frames();  // a proposed key is measured as any frame
    const bool key = std::find(given.begin(), given.end(), f) != given.end();
    if (key || f < job.timing.hold) continue;
    pooled.insert(pooled.end(), dev.data(), dev.data() + dev.size());
    out.volume_deviation_max = std::max(out.volume_deviation_max, out.measures[f].volume_deviation);
    SelfIntersectionReport crossing;
    if (check_intersections && job.self_intersections(f, out.frames[f], crossing))
      out.self_intersections.push_back(std::move(crossing));
  }
  out.area_p95 = quantile(Eigen::Map<Eigen::VectorXd>(pooled.data(), static_cast<Eigen::Index>(pooled.size())), 0.95);
  out.seconds_per_frame = seconds / (n + 1);

  std::vector<double> steps;
  for (int f = job.timing.hold; f < n; ++f)
    steps.push_back((out.frames[f + 1] - out.frames[f]).rowwise().norm().maxCoeff());
  std::vector<double> sorted = steps;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
  out.step_ratio = median > 0 ? sorted.back() / median : 0.0;
}

}  // namespace rigless::preroll
