#include "mesh_import_notes.h"

namespace rigless {

void append_mesh_notes(const MeshImportNotes& n, std::vector<std::string>& notes) {
  const std::pair<int, const char*> lines[] = {
      {n.skipped_primitives, "point/line primitive(s) or face(s) skipped (meshes are triangles)"},
      {n.zero_weights, "vertex(es) without skin weight bound to the skin's first joint"},
      {n.extra_influences, "vertex(es) with more than 4 influences kept their 4 strongest"},
      {n.rigid, "unskinned mesh node(s) baked to model space and bound rigidly to the joint above them"},
      {n.baked, "unskinned mesh node(s) baked to model space"},
      {n.mixed_attributes, "normal/UV set(s) dropped because not every primitive of the mesh has them"},
      {n.dangling_attributes, "normal/UV set(s) dropped: face corners refer to values the file does not have"},
      {n.dropped_morphs, "mesh(es) lost their morph targets: primitives disagree on the target count"},
      {n.mirrored, "mirrored mesh node(s): triangle winding reversed to stay counter-clockwise"},
      {n.in_between, "blend channel(s) with in-between shapes kept only their full-weight shape"},
      {n.extra_skins, "mesh(es) with several skin deformers kept the first"},
      {n.unknown_attributes, "unknown vertex attribute(s) skipped"},
      {n.missing_materials, "primitive(s) name a material the file does not have (materials are not read)"},
  };
  for (const auto& [count, text] : lines)
    if (count) notes.push_back(std::to_string(count) + " " + text);
}

}  // namespace rigless
