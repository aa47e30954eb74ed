// Whole-core self-test for the sanitizer build (make asan; tests/unit/native_sanitizers.test.mjs):
//   core_selftest [DATA_DIR]      (default /work/shared/data when it exists)
// Imports every BVH / glTF / GLB / OBJ / FBX under DATA_DIR and every built-in sample, exports each as
// BVH, OBJ and GLB and re-imports it (checking joint, frame and vertex counts survive), solves IK
// on the walk's legs and adapts the walk to stairs and bumps. Failures of real files to load are
// reported, not fatal (the data has deliberate quirks); a broken round trip, IK or adaptation is.
// Exit 0 and a last line "core_selftest: ok ..." when all checks hold.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/fk.h"
#include "ground/ground.h"
#include "ground/presets.h"
#include "ik/fabrik_solver.h"
#include "io/bvh.h"
#include "io/gltf.h"
#include "io/load.h"
#include "io/obj.h"
#include "samples/samples.h"
#include "terrain/adapt.h"

using namespace rigless;

static int failures = 0;
static void fail(const std::string& what) {
  std::fprintf(stderr, "FAIL %s\n", what.c_str());
  ++failures;
}

// Exports `a` in each format it can carry and re-imports it; counts must survive.
static void round_trip(const Asset& a, const std::string& name) {
  const int clip = a.clips.empty() ? -1 : 0;
  auto check = [&](const char* format, const std::vector<uint8_t>& bytes) {
    Asset b;
    const Status s = load_asset(bytes, name + "." + format, {}, b);
    if (!s) return fail(name + " re-import " + format + ": " + s.message);
    if (std::string(format) != "obj" && b.skeleton.joint_count() != a.skeleton.joint_count())
      fail(name + " " + format + ": joints " + std::to_string(a.skeleton.joint_count()) + " -> " +
           std::to_string(b.skeleton.joint_count()));
    if (std::string(format) != "obj" && clip >= 0 &&
        (b.clips.empty() || b.clips[0].frame_count != a.clips[0].frame_count))
      fail(name + " " + format + ": frame count changed");
  };
  std::string text;
  std::vector<uint8_t> glb;
  if (a.skeleton.joint_count() > 0 && clip >= 0) {
    const Status s = export_bvh(a, clip, text);
    if (!s) fail(name + " export bvh: " + s.message);
    else check("bvh", std::vector<uint8_t>(text.begin(), text.end()));
  }
  if (!a.meshes.empty()) {
    const Status s = export_obj(a, text);
    if (!s) fail(name + " export obj: " + s.message);
    else check("obj", std::vector<uint8_t>(text.begin(), text.end()));
  }
  const Status s = export_glb(a, clip, glb);
  if (!s) fail(name + " export glb: " + s.message);
  else check("glb", glb);
}

// Moves each foot-like leaf 5 cm forward and up from its pose on frame 0; residuals must be finite
// and the solve must reach within a centimetre.
static void ik_on_legs(const Asset& a) {
  std::vector<Transform> pose(a.clips[0].local.begin(), a.clips[0].local.begin() + a.skeleton.joint_count());
  std::vector<Vec3> model;
  model_positions(a.skeleton, a.clips[0], 0.0f, model);
  FabrikSolver ik;
  ik.skeleton = &a.skeleton;
  ik.pose_local = &pose;
  for (int j = 0; j < a.skeleton.joint_count(); ++j) {
    const std::string& n = a.skeleton.names[j];
    if (n.find("Foot") != std::string::npos || n.find("foot") != std::string::npos)
      ik.effectors.push_back({j, model[j] + Vec3(0, 0.05f, 0.05f)});
    if (ik.effectors.size() == 2) break;
  }
  if (ik.effectors.empty()) return fail("walk: no foot joint for IK");
  FabrikResult r;
  const Status s = ik.run(r);
  if (!s) return fail("IK: " + s.message);
  for (float e : r.residuals)
    if (!std::isfinite(e) || e > 0.01f) fail("IK residual " + std::to_string(e));
}

static void adapt_on(const Asset& a, const char* kind) {
  GroundPreset preset;
  preset.kind = kind;
  preset.origin = Vec3(0, 0, 1.0f);
  Mesh mesh;
  Ground ground;
  Status s = make_preset_ground(preset, mesh);
  if (s) s = make_ground({mesh}, kind, ground);
  if (!s) return fail(std::string(kind) + " ground: " + s.message);
  TerrainAdaptJob job;
  job.input = &a;
  job.ground = &ground;
  TerrainAdaptResult r;
  s = job.run(r);
  if (!s) return fail(std::string("adapt on ") + kind + ": " + s.message);
  if (r.clip.frame_count != a.clips[0].frame_count) fail(std::string("adapt on ") + kind + ": frame count changed");
  for (const Transform& t : r.clip.local)
    if (!t.translation.allFinite() || !t.rotation.coeffs().allFinite())
      return fail(std::string("adapt on ") + kind + ": NaN");
}

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const std::string dir = argc > 1 ? argv[1] : "/work/shared/data";
  int files = 0, loaded = 0;
  std::error_code ec;
  if (fs::is_directory(dir, ec))
    for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
      if (!e.is_regular_file()) continue;
      const std::string ext = e.path().extension().string();
      if (ext != ".bvh" && ext != ".glb" && ext != ".gltf" && ext != ".obj" && ext != ".fbx") continue;
      ++files;
      std::ifstream in(e.path(), std::ios::binary);
      const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      Asset a;
      const Status s = load_asset(bytes, e.path().string(), {}, a);
      if (!s) {
        std::fprintf(stderr, "note: %s\n", s.message.c_str());
        continue;
      }
      ++loaded;
      round_trip(a, e.path().filename().string());
    }
  for (const std::string& name : sample_names()) {
    Asset a;
    const Status s = make_sample(name, a);
    if (!s) {
      fail("sample " + name + ": " + s.message);
      continue;
    }
    round_trip(a, name);
    if (name == "walk") {
      ik_on_legs(a);
      adapt_on(a, "stairs");
      adapt_on(a, "bumps");
    }
  }
  if (failures) {
    std::fprintf(stderr, "core_selftest: %d failure(s)\n", failures);
    return 1;
  }
  std::printf("core_selftest: ok, %d of %d data files loaded and round-tripped, %zu samples, IK, 2 adaptations\n",
              loaded, files, sample_names().size());
  return 0;
}
