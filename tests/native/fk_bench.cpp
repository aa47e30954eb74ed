// Native twin of the WASM FK benchmark: fk_bench FILE [MIN_MS]
// Prints {"ops_per_s": joint transforms per second, "checksum": ...} as JSON.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/fk.h"
#include "io/load.h"

using namespace rigless;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: fk_bench FILE [MIN_MS]\n");
    return 2;
  }
  const double min_ms = argc > 2 ? std::stod(argv[2]) : 500.0;
  std::ifstream in(argv[1], std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Asset asset;
  Status s = load_asset(bytes, argv[1], LoadOptions{}, asset);
  if (!s || asset.clips.empty()) {
    std::fprintf(stderr, "fk_bench: %s\n", s ? "no clip" : s.message.c_str());
    return 2;
  }
  const Clip& clip = asset.clips[0];
  std::vector<Transform> local;
  std::vector<Mat4> model;
  double checksum = 0, transforms = 0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed_ms = 0;
  while (elapsed_ms < min_ms) {
    for (int f = 0; f < clip.frame_count; ++f) {
      clip.sample(static_cast<float>(f), local);
      local_to_model(asset.skeleton, local, model);
      checksum += model.back()(0, 3);
    }
    transforms += static_cast<double>(clip.frame_count) * clip.joint_count;
    elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  std::printf("{\"ops_per_s\": %.1f, \"checksum\": %.6f}\n", transforms / (elapsed_ms / 1000.0), checksum);
  return 0;
}
