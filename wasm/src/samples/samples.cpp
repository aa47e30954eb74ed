#include "samples.h"

#include "mannequin_mesh.h"
#include "mannequin_skeleton.h"
#include "walk_clip.h"

namespace rigless {

std::vector<std::string> sample_names() { return {"walk", "mannequin"}; }

Status make_sample(const std::string& name, Asset& out) {
  if (name != "walk" && name != "mannequin")
    return Status::error("unknown sample '" + name + "' (expected walk or mannequin)");
  Asset asset;
  asset.source_format = "sample";
  asset.skeleton = mannequin_skeleton();
  asset.meshes.push_back(mannequin_mesh(asset.skeleton));
  if (name == "walk") {
    asset.clips.push_back(walk_clip(asset.skeleton));
  } else {
    Clip rest;
    rest.name = "rest";
    rest.resize(1, asset.skeleton.joint_count());
    rest.local = asset.skeleton.rest_local;
    asset.clips.push_back(rest);
  }
  asset.notes.push_back("built-in sample '" + name + "', made by Rigless's own code");
  Status s = asset.validate();
  if (!s) return Status::error("sample '" + name + "': " + s.message);
  out = std::move(asset);
  return Status::success();
}

}  // namespace rigless
