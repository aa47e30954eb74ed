// Native twin of the crowd benchmark (tests/bench/cases/crowd.mjs):
//   crowd_bench CLIP AGENTS.txt THREADS EXTENT AMPLITUDE WAVELENGTH SPACING
// AGENTS.txt: one agent per line, "x z heading offset frames". Every agent's clip is placed
// (PlaceClipJob), adapted over one bumps ground (TerrainAdaptJob) and exported as GLB (not
// written), on THREADS threads sharing the read-only clip and ground, as the worker pool does
// with one core per worker. The wall time counts everything after the process starts: reading
// and parsing the clip, building the ground, all agents; cpu_s is the CPU time of all threads.
// Prints one JSON object.
#include <algorithm>
#include <atomic>
#include <sys/resource.h>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <numeric>
#include <vector>

#include "ground/presets.h"
#include "io/gltf.h"
#include "io/load.h"
#include "terrain/adapt.h"
#include "terrain/place_clip.h"

using namespace rigless;

struct Agent {
  float x, z, heading;
  int offset, frames;
};

int main(int argc, char** argv) {
  if (argc < 8) {
    std::fprintf(stderr, "usage: crowd_bench CLIP AGENTS.txt THREADS EXTENT AMPLITUDE WAVELENGTH SPACING\n");
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  std::ifstream in(argv[1], std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Asset asset;
  Status s = load_asset(bytes, argv[1], LoadOptions{}, asset);
  if (!s || asset.clips.empty()) {
    std::fprintf(stderr, "crowd_bench: %s\n", s ? "no clip" : s.message.c_str());
    return 2;
  }
  std::vector<Agent> agents;
  std::ifstream list(argv[2]);
  for (Agent a; list >> a.x >> a.z >> a.heading >> a.offset >> a.frames;) agents.push_back(a);
  const int threads = std::max(1, std::stoi(argv[3]));
  GroundPreset preset;
  preset.kind = "bumps";
  preset.extent = std::stof(argv[4]);
  preset.amplitude = std::stof(argv[5]);
  preset.wavelength = std::stof(argv[6]);
  preset.spacing = std::stof(argv[7]);
  Mesh mesh;
  Ground ground;
  s = make_preset_ground(preset, mesh);
  if (s) s = make_ground({mesh}, "bumps", ground);
  if (!s) {
    std::fprintf(stderr, "crowd_bench: %s\n", s.message.c_str());
    return 2;
  }

  std::atomic<int> next{0}, failed{0};
  std::atomic<long> frames{0};
  std::vector<float> drift(threads, 0.0f), sink(threads, 0.0f);
  std::vector<int> drift_agent(threads, -1);  // the agent with the thread's worst drift
  std::vector<int> sinking(threads, 0);  // agents with a foot point over 1 cm below its own dip
  auto work = [&](int t) {
    for (int i; (i = next++) < static_cast<int>(agents.size());) {
      const Agent& a = agents[i];
      PlaceClipJob place;
      place.input = &asset;
      place.x = a.x, place.z = a.z, place.heading_degrees = a.heading, place.offset = a.offset, place.frames = a.frames;
      Asset placed = asset;
      placed.clips.assign(1, Clip{});
      PlaceClipReport pr;
      TerrainAdaptJob job;
      job.input = &placed;
      job.ground = &ground;
      TerrainAdaptResult r;
      std::vector<uint8_t> glb;
      Status st = place.run(placed.clips[0], pr);
      if (st) st = job.run(r);
      if (st) {
        placed.clips[0] = std::move(r.clip);
        st = export_glb(placed, 0, glb);
      }
      if (!st) {
        if (failed++ == 0) std::fprintf(stderr, "crowd_bench: agent %d: %s\n", i, st.message.c_str());
        continue;
      }
      frames += placed.clips[0].frame_count;
      if (r.metrics.max_drift > drift[t]) drift[t] = r.metrics.max_drift, drift_agent[t] = i;
      sink[t] = std::max(sink[t], r.metrics.max_sink);
      sinking[t] += r.metrics.max_sink > 0.01f;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(work, t);
  for (std::thread& t : pool) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rusage use{};
  getrusage(RUSAGE_SELF, &use);
  const auto seconds = [](const timeval& t) { return t.tv_sec + t.tv_usec / 1e6; };
  const int worst = static_cast<int>(std::max_element(drift.begin(), drift.end()) - drift.begin());
  std::printf(
      "{\"agents\": %zu, \"failed\": %d, \"agent_frames\": %ld, \"threads\": %d, \"wall_s\": %.3f, "
      "\"cpu_s\": %.3f, \"agent_frames_per_s_per_core\": %.1f, \"max_drift\": %.5f, \"max_drift_agent\": %d, "
      "\"max_sink\": %.5f, "
      "\"agents_sinking\": %d}\n",
      agents.size(), failed.load(), frames.load(), threads, wall, seconds(use.ru_utime) + seconds(use.ru_stime),
      frames / wall / threads, drift[worst], drift_agent[worst], *std::max_element(sink.begin(), sink.end()),
      std::accumulate(sinking.begin(), sinking.end(), 0));
  return failed ? 1 : 0;
}
