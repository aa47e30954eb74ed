// Native twin of the WASM pre-roll benchmark: preroll_bench TRIANGLES [FRAMES]
// Poisson pre-roll of the generated tube (bend 120°, twist 90°) with about TRIANGLES triangles.
// Default job (sign-consistent paths, volume kept). Prints {"triangles", "factor_s", "prepare_s",
// "frames_per_s", "area_p95", "volume_deviation"} as JSON.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "preroll/preroll_sequence.h"
#include "preroll/tube.h"

using namespace rigless::preroll;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: preroll_bench TRIANGLES [FRAMES]\n");
    return 2;
  }
  const double triangles = std::stod(argv[1]);
  const int frames = argc > 2 ? std::stoi(argv[2]) : 20;
  // 2 * segments * rings triangles with rings = 1.5 * segments keeps the tube's faces square-ish.
  const int segments = static_cast<int>(std::round(std::sqrt(triangles / 3.0)));
  PrerollJob job;
  make_tube(1.0, 10.0, segments, static_cast<int>(1.5 * segments), job.neutral, job.F);
  bend_twist_tube(job.neutral, 10.0, 120.0, 90.0, job.target);
  job.timing.frames = frames;
  const auto start = std::chrono::steady_clock::now();
  if (rigless::Status s = job.prepare(); !s) {
    std::fprintf(stderr, "preroll_bench: %s\n", s.message.c_str());
    return 2;
  }
  const double prepare_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  PrerollSequence seq;
  evaluate_sequence(job, PrerollMethod::poisson, seq, false);
  std::printf(
      "{\"triangles\": %ld, \"factor_s\": %.6f, \"prepare_s\": %.6f, \"frames_per_s\": %.3f, \"area_p95\": %.6f, "
      "\"volume_deviation\": %.6f}\n",
      static_cast<long>(job.F.rows()), job.poisson.factor_seconds, prepare_s, 1.0 / seq.seconds_per_frame, seq.area_p95,
      seq.volume_deviation_max);
  return 0;
}
