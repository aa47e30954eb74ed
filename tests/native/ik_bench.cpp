// Native FABRIK benchmark, the reference the WASM build is compared with (tests/bench/cases/ik.mjs).
// Usage: ik_bench <joints> <bone_length> <tolerance> <max_iterations> <min_ms> < targets
// The chain is `joints` joints in a straight line along +Z (three-ik needs +Z bones), root fixed at the origin, no limits;
// stdin holds #T*3 whitespace-separated target coordinates (model space). Every target is solved
// from the rest pose, in passes over all targets until min_ms have passed.
// Prints one JSON object: { solves, solves_per_s, iterations, mean_error, max_error }.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "ik/fabrik_solver.h"

using namespace rigless;

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: ik_bench <joints> <bone_length> <tolerance> <max_iterations> <min_ms> < targets\n");
    return 2;
  }
  const int joints = std::atoi(argv[1]);
  const float bone = std::strtof(argv[2], nullptr);
  const double min_ms = std::strtod(argv[5], nullptr);
  Skeleton sk;
  for (int j = 0; j < joints; ++j) {
    sk.names.push_back("j" + std::to_string(j));
    sk.parents.push_back(j - 1);
    Transform t;
    if (j > 0) t.translation = Vec3(0, 0, bone);
    sk.rest_local.push_back(t);
  }
  std::vector<Vec3> targets;
  for (float x, y, z; std::cin >> x >> y >> z;) targets.emplace_back(x, y, z);
  if (targets.empty()) {
    std::fprintf(stderr, "ik_bench: no targets on stdin\n");
    return 2;
  }

  FabrikSolver ik;
  ik.skeleton = &sk;
  ik.tolerance = std::strtof(argv[3], nullptr);
  ik.max_iterations = std::atoi(argv[4]);
  ik.effectors.assign(1, IkEffector{});
  ik.effectors[0].joint = joints - 1;
  FabrikResult result;
  FabrikContext context;
  if (Status s = ik.prepare(context); !s) {  // the structure is checked and set up once
    std::fprintf(stderr, "ik_bench: %s\n", s.message.c_str());
    return 1;
  }

  double iterations = 0, error_sum = 0, error_max = 0, solves = 0, elapsed_ms = 0;
  const auto start = std::chrono::steady_clock::now();
  while (elapsed_ms < min_ms || solves == 0) {
    for (const Vec3& t : targets) {
      ik.effectors[0].target_model = t;
      if (Status s = ik.solve_prepared(result, context); !s) {
        std::fprintf(stderr, "ik_bench: %s\n", s.message.c_str());
        return 1;
      }
      iterations += result.iterations;
      error_sum += result.residuals[0];
      if (result.residuals[0] > error_max) error_max = result.residuals[0];
      ++solves;
    }
    elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  std::printf("{\"solves\": %.0f, \"solves_per_s\": %.1f, \"iterations\": %.3f, \"mean_error\": %.3g, \"max_error\": %.3g}\n",
              solves, solves / (elapsed_ms / 1000.0), iterations / solves, error_sum / solves, error_max);
  return 0;
}
