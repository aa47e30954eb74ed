// OBJ import: one pass collects the vertex attributes and faces (with their lines, for errors),
// then each group becomes a Mesh with its own vertices, in file order.
#include "obj.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "../core/limits.h"
#include "obj_triangulate.h"
#include "text_scan.h"
#include "units.h"

namespace rigless {
namespace {

// A texture coordinate or normal index that counts back past the first one (dropped, like too large ones).
constexpr int kBeforeFirst = std::numeric_limits<int>::max();

struct Corner {
  int v = -1, vt = -1, vn = -1;  // 0-based, -1 when absent
};

struct Face {
  int line;
  int group;
  size_t first;  // into the corner list
  size_t count;
};

struct ObjFile {
  std::vector<Vec3> positions;
  std::vector<Eigen::Vector2d> uvs;  // as in the file (origin bottom-left), double so the flip is exact
  std::vector<Vec3> normals;
  std::vector<Corner> corners;
  std::vector<Face> faces;
  std::vector<std::string> groups;  // names in order of first face
  std::set<std::string> ignored;    // statements we skip, for a note
};

bool letters_only(std::string_view word) {
  for (char c : word)
    if (!std::isalpha(static_cast<unsigned char>(c)) && c != '_') return false;
  return !word.empty();
}

class ObjParser {
 public:
  explicit ObjParser(const std::string& text) : s_(text) {}

  Status run(ObjFile& f) {
    int group = -1;  // current group index into f.groups, -1 = "default" not yet created
    std::string group_name = "default";
    std::map<std::string, int> group_index;
    std::string_view key;
    while (s_.next_line()) {
      if (!s_.next_token(key) || key[0] == '#') continue;
      Status st;
      if (key == "v") {
        if (!(st = limits::check("vertices", f.positions.size() + 1, limits::kVertices))) return error(st.message);
        Vec3 p;
        st = numbers("vertex", 3, 7, p.data(), 3);
        f.positions.push_back(p);
      } else if (key == "vt") {
        Eigen::Vector2d t(0, 0);
        st = numbers("texture coordinate", 1, 3, t.data(), 2);
        f.uvs.push_back(t);
      } else if (key == "vn") {
        Vec3 n;
        st = numbers("normal", 3, 3, n.data(), 3);
        f.normals.push_back(n);
      } else if (key == "f") {
        if (group < 0) {
          auto [it, fresh] = group_index.emplace(group_name, static_cast<int>(f.groups.size()));
          if (fresh) f.groups.push_back(group_name);
          group = it->second;
        }
        st = face(f, group);
      } else if (key == "o" || key == "g") {
        const std::string_view name = s_.rest_of_line();
        group_name = name.empty() ? "default" : utf8_name(name);
        group = -1;  // created on its first face, so empty groups make no mesh
      } else if (key == "s" || key == "usemtl" || key == "mtllib") {
        // materials and smoothing groups carry nothing the core keeps
      } else if (letters_only(key)) {
        f.ignored.insert(std::string(key));
      } else {
        return error("not an OBJ statement: " + quoted(key));
      }
      if (!st) return st;
    }
    if (f.positions.empty()) return Status::error("the file has no vertices ('v' lines)");
    return Status::success();
  }

 private:
  Status error(const std::string& message) const { return Status::error(s_.where() + ": " + message); }

  // Reads min..max numbers, keeping the first `keep` in out (later ones stay as they were).
  template <typename Scalar>
  Status numbers(const char* what, int min, int max, Scalar* out, int keep) {
    std::string_view tok;
    int n = 0;
    for (; s_.next_token(tok); ++n) {
      double v;
      if (n >= max) return error(std::string(what) + " has more than " + std::to_string(max) + " numbers");
      if (!parse_finite(tok, v)) return error(std::string(what) + ": " + quoted(tok) + " is not a finite number");
      if (n < keep) out[n] = static_cast<Scalar>(v);
    }
    if (n < min)
      return error(std::string(what) + " needs at least " + std::to_string(min) + " numbers, has " + std::to_string(n));
    return Status::success();
  }

  // "7", "7/3", "7//2", "7/3/2"; negative counts back from the last element read so far.
  Status index(std::string_view part, size_t count_so_far, const char* what, int& out) {
    double v;
    if (!parse_finite(part, v) || v != std::floor(v) || v == 0)
      return error("face: " + quoted(part) + " is not a valid " + what + " index (OBJ counts from 1)");
    if (v < 0) {
      if (-v > static_cast<double>(count_so_far)) {
        if (std::string_view(what) != "vertex") return out = kBeforeFirst, Status::success();  // dropped later
        return error("face: " + std::string(what) + " index " + std::string(part) + " reaches before the first " +
                     what);
      }
      out = static_cast<int>(static_cast<double>(count_so_far) + v);
    } else {
      if (v > 2e9) return error("face: " + std::string(what) + " index " + std::string(part) + " is out of range");
      out = static_cast<int>(v) - 1;  // range checked once the whole file is read
    }
    return Status::success();
  }

  Status face(ObjFile& f, int group) {
    Face face{s_.line(), group, f.corners.size(), 0};
    std::string_view tok;
    while (s_.next_token(tok)) {
      Corner c;
      const size_t s1 = tok.find('/');
      const size_t s2 = s1 == std::string_view::npos ? s1 : tok.find('/', s1 + 1);
      Status st = index(tok.substr(0, s1), f.positions.size(), "vertex", c.v);
      if (st && s1 != std::string_view::npos) {
        const std::string_view t = tok.substr(s1 + 1, s2 == std::string_view::npos ? s2 : s2 - s1 - 1);
        if (!t.empty()) st = index(t, f.uvs.size(), "texture coordinate", c.vt);
        if (st && s2 != std::string_view::npos) st = index(tok.substr(s2 + 1), f.normals.size(), "normal", c.vn);
      }
      if (!st) return st;
      f.corners.push_back(c);
      ++face.count;
      if (face.count > 2 && !(st = limits::check("triangles", triangles_ + face.count - 2, limits::kTriangles)))
        return error(st.message);
    }
    if (face.count < 3) return error("face has " + std::to_string(face.count) + " vertices, needs at least 3");
    triangles_ += face.count - 2;
    f.faces.push_back(face);
    return Status::success();
  }

  TextScanner s_;
  uint64_t triangles_ = 0;  // after triangulation, over all groups
};

// A vertex index past the file's vertices would give wrong geometry: refused. A texture coordinate or
// normal index past the file's loses none (Blender, three.js and tinyobjloader load such files): the
// reference is dropped, so that attribute is dropped on the meshes whose corners lack it, with a note.
Status check_ranges(ObjFile& f, std::vector<std::string>& notes) {
  struct Missing {
    const char* what;
    size_t count = 0;
    std::string first;
  } missing[2] = {{"texture coordinates", 0, ""}, {"normals", 0, ""}};
  for (const Face& face : f.faces)
    for (size_t k = face.first; k < face.first + face.count; ++k) {
      Corner& c = f.corners[k];
      if (c.v >= static_cast<int>(f.positions.size()))
        return Status::error("line " + std::to_string(face.line) + ": face uses vertex " + std::to_string(c.v + 1) +
                             " but the file has " + std::to_string(f.positions.size()));
      auto drop = [&](int& index, size_t n, Missing& m) {
        if (index < static_cast<int>(n)) return;
        if (m.count++ == 0)
          m.first = "line " + std::to_string(face.line) + " uses " +
                    (index == kBeforeFirst ? std::string("one before the first") : std::to_string(index + 1)) +
                    ", the file has " + std::to_string(n);
        index = -1;
      };
      drop(c.vt, f.uvs.size(), missing[0]);
      drop(c.vn, f.normals.size(), missing[1]);
    }
  for (const Missing& m : missing)
    if (m.count)
      notes.push_back(std::to_string(m.count) + " face corners refer to " + m.what +
                      " the file does not have (first: " + m.first +
                      "): those references are dropped, the geometry is kept");
  return Status::success();
}

// Per-vertex attribute from per-corner indices: kept when every corner of a vertex has one and
// they agree in value; `why` says otherwise.
template <typename T>
bool per_vertex(const std::vector<T>& values, const std::vector<std::pair<int, int>>& vertex_and_index, size_t nv,
                std::vector<T>& out, std::string& why) {
  std::vector<int> chosen(nv, -1);
  size_t conflicts = 0;
  for (const auto& [v, i] : vertex_and_index) {
    if (i < 0) return why = "some face corners have none", false;
    if (chosen[v] < 0) chosen[v] = i;
    else if (chosen[v] != i && values[chosen[v]] != values[i]) ++conflicts;
  }
  if (conflicts)
    return why = std::to_string(conflicts) + " face corners disagree with another corner of their vertex (seams)",
           false;
  out.resize(nv);
  for (size_t v = 0; v < nv; ++v) out[v] = values[chosen[v]];
  return true;
}

// Meshes that lost an attribute, summed up in one note.
struct Dropped {
  explicit Dropped(const char* attribute) : what(attribute) {}
  void add(const std::string& mesh, const std::string& why) {
    if (count++ == 0) first = "first '" + mesh + "': " + why;
  }
  std::string note(size_t meshes) const {
    return std::string(what) + " dropped on " + std::to_string(count) + " of " + std::to_string(meshes) + " meshes (" +
           first + "); vertices are kept as in the file, not split";
  }
  const char* what;
  size_t count = 0;
  std::string first;
};

// What the meshes of a file had converted or dropped, for the notes.
struct Tally {
  size_t ear_clipped = 0, non_convex_quads = 0;
  bool flipped_uvs = false;
  Dropped uvs{"UVs"}, normals{"normals"};
};

// The mesh of one group: the vertices its faces use, in file order, triangulated faces, and UVs
// and normals when they map one to one. local: #V scratch, file vertex -> mesh vertex.
Mesh group_mesh(const ObjFile& f, const std::string& name, const std::vector<size_t>& faces, float scale,
                std::vector<int>& local, Tally& tally) {
  Mesh m;
  m.name = name;
  std::vector<int> used;
  for (size_t fi : faces)
    for (size_t k = 0; k < f.faces[fi].count; ++k) used.push_back(f.corners[f.faces[fi].first + k].v);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  for (size_t i = 0; i < used.size(); ++i) {
    local[used[i]] = static_cast<int>(i);
    m.positions.push_back(f.positions[used[i]]);
  }
  std::vector<std::pair<int, int>> uv_corners, normal_corners;  // (mesh vertex, file attribute index)
  std::vector<uint32_t> polygon;
  for (size_t fi : faces) {
    polygon.clear();
    for (size_t k = 0; k < f.faces[fi].count; ++k) {
      const Corner& c = f.corners[f.faces[fi].first + k];
      polygon.push_back(static_cast<uint32_t>(local[c.v]));
      uv_corners.emplace_back(local[c.v], c.vt);
      normal_corners.emplace_back(local[c.v], c.vn);
    }
    const PolygonKind kind = triangulate_polygon(m.positions, polygon, m.triangles);
    tally.ear_clipped += kind == PolygonKind::kEarClipped;
    tally.non_convex_quads += kind == PolygonKind::kNonConvexQuad;
  }
  std::vector<Eigen::Vector2d> uvs;
  std::string why;
  if (!f.uvs.empty() && !per_vertex(f.uvs, uv_corners, used.size(), uvs, why)) tally.uvs.add(name, why);
  for (const Eigen::Vector2d& t : uvs) m.uvs.emplace_back(static_cast<float>(t.x()), static_cast<float>(1.0 - t.y()));
  tally.flipped_uvs = tally.flipped_uvs || !m.uvs.empty();
  if (!f.normals.empty() && !per_vertex(f.normals, normal_corners, used.size(), m.normals, why))
    tally.normals.add(name, why);
  for (Vec3& p : m.positions) p *= scale;
  return m;
}

// OBJ has no units: the numbers are metres unless the caller gives a scale; say which unit the
// height suggests otherwise.
std::string unit_note(const std::vector<Vec3>& positions, const ObjImportOptions& options) {
  if (options.unit_scale > 0.0f) return "units: " + format_number(options.unit_scale, 6) + " m/unit as given";
  float lo = INFINITY, hi = -INFINITY;
  for (const Vec3& p : positions) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
  const float height = hi - lo;
  std::string note =
      "units: OBJ has none, the file's numbers are kept as metres (height " + format_number(height) + ")";
  const LengthUnit unit = guess_length_unit(height);
  if (unit.metres_per_unit != 1.0f)
    note += "; the height suggests " + describe(unit) + ": give a unit scale of " +
            format_number(unit.metres_per_unit, 6) + " to convert";
  return note;
}

}  // namespace

Status import_obj(const std::string& text, const ObjImportOptions& options, Asset& out) {
  if (options.unit_scale != 0.0f && (!(options.unit_scale > 0.0f) || !std::isfinite(options.unit_scale)))
    return Status::error("unit scale must be a positive number");
  ObjFile f;
  Status st = ObjParser(text).run(f);
  if (!st) return st;
  st = check_ranges(f, out.notes);
  if (!st) return st;

  const float scale = options.unit_scale > 0.0f ? options.unit_scale : 1.0f;
  out.source_format = "obj";
  out.unit_scale = scale;
  if (f.faces.empty()) {  // a point cloud: keep the vertices as one mesh
    Mesh m;
    m.name = "default";
    for (const Vec3& p : f.positions) m.positions.push_back(p * scale);
    out.meshes.push_back(std::move(m));
    out.notes.push_back("the file has no faces: its vertices are kept as a mesh without triangles");
  }
  std::vector<std::vector<size_t>> faces_of(f.groups.size());
  for (size_t i = 0; i < f.faces.size(); ++i) faces_of[f.faces[i].group].push_back(i);
  Tally tally;
  std::vector<int> local(f.positions.size(), -1);
  for (size_t g = 0; g < f.groups.size(); ++g)
    out.meshes.push_back(group_mesh(f, f.groups[g], faces_of[g], scale, local, tally));

  for (const Dropped* d : {&tally.uvs, &tally.normals})
    if (d->count) out.notes.push_back(d->note(f.groups.size()));
  if (tally.flipped_uvs) out.notes.push_back("UVs: v flipped (1 - v) from OBJ's bottom-left origin to glTF's top-left");
  if (tally.ear_clipped)
    out.notes.push_back(std::to_string(tally.ear_clipped) + " non-convex polygons triangulated by ear clipping");
  if (tally.non_convex_quads)
    out.notes.push_back(std::to_string(tally.non_convex_quads) +
                        " non-convex quads split from their first vertex like the others, so that shapes of one "
                        "topology triangulate alike");
  if (!f.ignored.empty()) {
    std::string list;
    for (const std::string& k : f.ignored) list += (list.empty() ? "" : ", ") + k;
    out.notes.push_back("ignored OBJ statements: " + list);
  }
  out.notes.push_back(unit_note(f.positions, options));
  return Status::success();
}

}  // namespace rigless
