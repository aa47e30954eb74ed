// Native FABRIK benchmark, the reference the WASM build is compared with (tests/bench/cases/ik.mjs).
// Usage: ik_bench <solver> <joints> <bone_length> <tolerance> <max_iterations> <min_ms> < targets
//   solver: general    FabrikSolver::prepare() once, solve_prepared() per target on its tree path
//                      (chain_path = false: the path for trees, limits and orientations)
//           chain      FabrikSolver::prepare_chain() once, solve_chain() per target (positions only)
//           chain-pose the same, then chain_pose() (local rotations)
// The chain is `joints` joints in a straight line along +Z (three-ik needs +Z bones), root fixed
// at the origin, no limits; stdin holds #T*3 whitespace-separated target coordinates (model
// space). Every target is solved from the rest pose, in passes over all targets until min_ms
// have passed. Prints one JSON object: { solves, solves_per_s, iterations, mean_error, max_error }.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "ik/fabrik_solver.h"

using namespace rigless;

int main(int argc, char** argv) {
  const std::string solver = argc == 7 ? argv[1] : "";
  if (solver != "general" && solver != "chain" && solver != "chain-pose") {
    std::fprintf(stderr,
                 "usage: ik_bench <general|chain|chain-pose> <joints> <bone_length> <tolerance> <max_iterations> "
                 "<min_ms> < targets\n");
    return 2;
  }
  const int joints = std::atoi(argv[2]);
  const float bone = std::strtof(argv[3], nullptr);
  const float tolerance = std::strtof(argv[4], nullptr);
  const int max_iterations = std::atoi(argv[5]);
  const double min_ms = std::strtod(argv[6], nullptr);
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

  // The structure is checked and set up once; each solve returns its iterations and error.
  FabrikSolver ik;
  ik.skeleton = &sk;
  ik.tolerance = tolerance;
  ik.max_iterations = max_iterations;
  ik.effectors.assign(1, IkEffector{});
  ik.effectors[0].joint = joints - 1;
  ik.chain_path = solver != "general";
  FabrikResult result;
  FabrikContext context;
  const bool general = solver == "general", with_pose = solver == "chain-pose";
  if (Status s = general ? ik.prepare(context) : ik.prepare_chain(context); !s) {
    std::fprintf(stderr, "ik_bench: %s\n", s.message.c_str());
    return 1;
  }

  double iterations = 0, error_sum = 0, error_max = 0, solves = 0, elapsed_ms = 0;
  const auto start = std::chrono::steady_clock::now();
  while (elapsed_ms < min_ms || solves == 0) {
    for (const Vec3& t : targets) {
      ik.effectors[0].target_model = t;
      const Status s = general ? ik.solve_prepared(result, context) : ik.solve_chain(result, context);
      float error = s ? result.residuals[0] : 0.0f;
      if (s && with_pose) error = ik.chain_pose(result, context);
      iterations += result.iterations;
      if (!s) {
        std::fprintf(stderr, "ik_bench: %s\n", s.message.c_str());
        return 1;
      }
      error_sum += error;
      if (error > error_max) error_max = error;
      ++solves;
    }
    elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  std::printf(
      "{\"solves\": %.0f, \"solves_per_s\": %.1f, \"iterations\": %.3f, \"mean_error\": %.3g, \"max_error\": %.3g}\n",
      solves, solves / (elapsed_ms / 1000.0), iterations / solves, error_sum / solves, error_max);
  return 0;
}
