// OBJ export: every mesh as an object, numbers with enough digits to re-import the same floats.
#include "obj.h"

#include <cctype>
#include <cstdio>
#include <set>

namespace rigless {
namespace {

// "key x y z" with 9 significant digits, which give back the same float.
void append(std::string& out, const char* key, const float* values, int n) {
  char buf[24];
  out += key;
  for (int k = 0; k < n; ++k) {
    std::snprintf(buf, sizeof buf, " %.9g", static_cast<double>(values[k]) + 0.0);
    out += buf;
  }
  out += '\n';
}

// A mesh name usable after "o" and distinct from the ones written before (re-import would merge
// two objects of the same name).
std::string object_name(const Mesh& mesh, size_t index, std::set<std::string>& taken) {
  std::string base;
  for (char c : mesh.name) base += (c == '\n' || c == '\r') ? ' ' : c;
  while (!base.empty() && std::isspace(static_cast<unsigned char>(base.back()))) base.pop_back();
  if (base.empty()) base = "mesh" + std::to_string(index);
  std::string name = base;
  for (int k = 2; !taken.insert(name).second; ++k) name = base + "_" + std::to_string(k);
  return name;
}

}  // namespace

Status export_obj(const Asset& asset, std::string& out_text) {
  if (asset.meshes.empty()) return Status::error("nothing to write as OBJ: the asset has no mesh");
  for (const Mesh& m : asset.meshes) {
    Status st = m.validate(asset.skeleton.joint_count());
    if (!st) return st;
    for (const Vec3& n : m.normals)
      if (!n.allFinite()) return Status::error("mesh '" + m.name + "' has a non-finite normal");
    for (const Eigen::Vector2f& t : m.uvs)
      if (!t.allFinite()) return Status::error("mesh '" + m.name + "' has a non-finite UV");
  }
  out_text = "# Rigless OBJ export (metres, +Y up)\n";
  std::set<std::string> taken;
  size_t v_base = 1, vt_base = 1, vn_base = 1;  // OBJ indices count from 1 across the whole file
  for (size_t i = 0; i < asset.meshes.size(); ++i) {
    const Mesh& m = asset.meshes[i];
    out_text += "o " + object_name(m, i, taken) + "\n";
    for (const Vec3& p : m.positions) append(out_text, "v", p.data(), 3);
    for (const Eigen::Vector2f& t : m.uvs) {
      // OBJ's v grows upwards; 1 - v is exact in double and 17 digits carry it, so re-import
      // (which flips back in double) gives the same float.
      char buf[64];
      std::snprintf(buf, sizeof buf, "vt %.9g %.17g\n", static_cast<double>(t.x()) + 0.0,
                    1.0 - static_cast<double>(t.y()));
      out_text += buf;
    }
    for (const Vec3& n : m.normals) append(out_text, "vn", n.data(), 3);
    const bool uv = !m.uvs.empty(), normal = !m.normals.empty();
    for (const auto& tri : m.triangles) {
      out_text += 'f';
      for (uint32_t v : tri) {
        out_text += ' ' + std::to_string(v_base + v);
        if (uv || normal) out_text += '/';
        if (uv) out_text += std::to_string(vt_base + v);
        if (normal) out_text += '/' + std::to_string(vn_base + v);
      }
      out_text += '\n';
    }
    v_base += m.positions.size();
    vt_base += m.uvs.size();
    vn_base += m.normals.size();
  }
  return Status::success();
}

}  // namespace rigless
