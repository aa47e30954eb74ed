// A whole pre-roll evaluated frame by frame, with its sequence-level quality numbers.
#pragma once
#include <vector>

#include "preroll_job.h"

namespace rigless::preroll {

struct PrerollSequence {
  std::vector<Vertices> frames;          // N + 1 shapes #V by 3, frame 0 = aligned neutral, N = target
  std::vector<FrameMeasures> measures;   // N + 1
  // Over the in-between frames (neither a given key nor held): all faces of all those frames pooled.
  double area_p95 = 0.0;
  double volume_deviation_max = 0.0;
  // Continuity: per frame the largest vertex step to the next frame; largest over median of
  // those steps on the moving frames (1 for uniform motion).
  double step_ratio = 0.0;
  double seconds_per_frame = 0.0;        // evaluation only, measures excluded
  // In-between frames with triangles crossing that do not cross in the keys (when checked).
  std::vector<SelfIntersectionReport> self_intersections;
};

// job  prepared; method  Poisson or the linear baseline; out  (output).
// check_intersections  also look for self-intersecting in-between frames (a grid pass per frame).
void evaluate_sequence(const PrerollJob& job, PrerollMethod method, PrerollSequence& out,
                       bool check_intersections = true);

}  // namespace rigless::preroll
