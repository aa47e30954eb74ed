// Wavefront OBJ meshes: import (v, vt, vn, f with any index form, negative indices, polygons
// triangulated, o/g groups as separate meshes) and export.
#pragma once
#include <string>

#include "../core/asset.h"

namespace rigless {

struct ObjImportOptions {
  float unit_scale = 0.0f;  // metres per file unit; 0 = keep the file's numbers as metres (OBJ has no
                            // units), with a note when the figure's height suggests another unit
};

// One Mesh per group name ("o" or "g", in order of first use; faces before any group go to
// "default"). Each mesh holds the vertices its faces use, in the order of the file, and quads are
// always split from their first vertex (obj_triangulate.h), so two files of the same topology give
// meshes of the same topology. UVs and normals are kept when every vertex
// has exactly one of each, else dropped with a note (vertices are never split). Comments, mtllib,
// usemtl and s are ignored. Face references to texture coordinates or
// normals the file lacks are dropped with a note (the geometry is whole); a vertex index past the
// file's vertices is refused. Errors name the line ("line 12: ...").
Status import_obj(const std::string& text, const ObjImportOptions& options, Asset& out);

// Every mesh of the asset as an object ("o <name>") with v, vt and vn (when present) and f, with
// 9 significant digits so that re-import gives the same floats.
Status export_obj(const Asset& asset, std::string& out_text);

}  // namespace rigless
