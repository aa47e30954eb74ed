// Wavefront OBJ meshes: polygons are triangulated; groups/objects become separate meshes only
// in the note (the import keeps one mesh with all faces).
#pragma once
#include <string>

#include "../core/asset.h"

namespace rigless {

Status import_obj(const std::string& text, Asset& out);
Status export_obj(const Mesh& mesh, std::string& out_text);

}  // namespace rigless
