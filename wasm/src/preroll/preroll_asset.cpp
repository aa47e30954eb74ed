#include "preroll_asset.h"

#include <cmath>
#include <cstdio>

namespace rigless::preroll {

Mesh preroll_mesh(const Vertices& X, const Faces& F, const std::string& name) {
  Mesh mesh;
  mesh.name = name;
  mesh.positions.resize(static_cast<size_t>(X.rows()));
  for (Eigen::Index v = 0; v < X.rows(); ++v) mesh.positions[v] = X.row(v).transpose().cast<float>();
  mesh.triangles.resize(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) mesh.triangles[f][k] = static_cast<uint32_t>(F(f, k));
  return mesh;
}

Status preroll_sequence_asset(const PrerollJob& job, PrerollMethod method, const std::string& name, float fps,
                              Asset& out) {
  if (!(fps > 0.0f) || !std::isfinite(fps)) return Status::error("pre-roll GLB: fps must be positive");
  const int n = job.timing.frames;
  out = Asset{};
  out.source_format = "glb";
  Vertices X0, X;
  job.frame(0, method, X0);
  Mesh mesh = preroll_mesh(X0, job.F, name);
  for (int f = 1; f <= n; ++f) {
    job.frame(f, method, X);
    char label[32];
    std::snprintf(label, sizeof label, "frame_%04d", f);
    MorphTarget t{label, {}};
    t.position_deltas.resize(static_cast<size_t>(X.rows()));
    // Deltas in double, then rounded once: base + delta is frame f to float precision.
    for (Eigen::Index v = 0; v < X.rows(); ++v) t.position_deltas[v] = (X.row(v) - X0.row(v)).transpose().cast<float>();
    mesh.morph_targets.push_back(std::move(t));
  }
  out.meshes.push_back(std::move(mesh));
  Clip clip;
  clip.name = name;
  clip.fps = fps;
  clip.resize(n + 1, 0);
  MorphWeights w{0, n, std::vector<float>(static_cast<size_t>(n + 1) * n, 0.0f)};
  for (int f = 1; f <= n; ++f) w.weights[static_cast<size_t>(f) * n + (f - 1)] = 1.0f;
  clip.morph_weights.push_back(std::move(w));
  out.clips.push_back(std::move(clip));
  return out.validate();
}

}  // namespace rigless::preroll
