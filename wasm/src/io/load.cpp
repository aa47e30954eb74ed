#include "load.h"

#include <algorithm>
#include <cctype>

#include "../core/limits.h"
#include "bvh.h"
#include "fbx.h"
#include "gltf.h"
#include "obj.h"
#include "usd.h"

namespace rigless {

static std::string lower_extension(const std::string& name) {
  const size_t dot = name.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string ext = name.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string detect_format(const std::vector<uint8_t>& bytes, const std::string& file_name) {
  if (bytes.size() >= 4 && bytes[0] == 'g' && bytes[1] == 'l' && bytes[2] == 'T' && bytes[3] == 'F') return "glb";
  static const char kFbxBinary[] = "Kaydara FBX Binary";
  if (bytes.size() >= 18 && std::equal(kFbxBinary, kFbxBinary + 18, bytes.begin())) return "fbx";
  size_t i = 0;
  if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF) i = 3;  // UTF-8 BOM
  while (i < bytes.size() && std::isspace(bytes[i])) ++i;
  if (i < bytes.size() && bytes[i] == '{') return "gltf";
  static const char kHierarchy[] = "HIERARCHY";
  if (bytes.size() - i >= 9 && std::equal(kHierarchy, kHierarchy + 9, bytes.begin() + i)) return "bvh";
  static const char kFbxAscii[] = "; FBX ";  // ASCII FBX opens with "; FBX 7.4.0 project file"
  if (bytes.size() - i >= 6 && std::equal(kFbxAscii, kFbxAscii + 6, bytes.begin() + i)) return "fbx";
  if (looks_like_usd(bytes)) return "usd";
  const std::string ext = lower_extension(file_name);
  if (ext == "bvh" || ext == "glb" || ext == "gltf" || ext == "obj" || ext == "fbx") return ext;
  if (ext == "usd" || ext == "usda" || ext == "usdc" || ext == "usdz") return "usd";
  return "";
}

Status load_asset(const std::vector<uint8_t>& bytes, const std::string& file_name, const LoadOptions& options,
                  Asset& out) {
  out = Asset{};
  if (bytes.empty()) return Status::error(file_name + ": file is empty");
  if (Status s = limits::check("file bytes", bytes.size(), limits::kFileBytes); !s)
    return Status::error(file_name + ": " + s.message);
  const std::string format = detect_format(bytes, file_name);
  Status s;
  if (format == "bvh") {
    BvhImportOptions o;
    o.unit_scale = options.unit_scale;
    s = import_bvh(std::string(bytes.begin(), bytes.end()), o, out);
  } else if (format == "glb" || format == "gltf") {
    s = import_gltf(bytes, out);
  } else if (format == "fbx") {
    FbxImportOptions o;
    o.unit_scale = options.unit_scale;
    s = import_fbx(bytes, o, out);
  } else if (format == "obj") {
    ObjImportOptions o;
    o.unit_scale = options.unit_scale;
    s = import_obj(std::string(bytes.begin(), bytes.end()), o, out);
  } else if (format == "usd") {
    UsdImportOptions o;
    o.unit_scale = options.unit_scale;
    s = import_usd(bytes, file_name, o, out);
  } else {
    return Status::error(file_name + ": unknown format (expected BVH, FBX, GLB, glTF, OBJ or USD)");
  }
  if (!s) return Status::error(file_name + ": " + s.message);
  if (out.source_format.empty()) out.source_format = format;
  s = out.validate();
  if (!s) return Status::error(file_name + ": " + s.message);
  return Status::success();
}

}  // namespace rigless
