// What the mesh importers (glTF, FBX) converted or dropped, counted while reading and said once
// per kind in the asset's notes, in the same words for every format.
#pragma once
#include <string>
#include <vector>

namespace rigless {

struct MeshImportNotes {
  int skipped_primitives = 0;  // point/line primitives or faces: meshes are triangles
  int zero_weights = 0;        // skinned vertices without weight, bound to the skin's first joint
  int extra_influences = 0;    // vertices with more than 4 influences
  int rigid = 0;               // unskinned mesh nodes bound rigidly to the joint above them
  int baked = 0;               // unskinned mesh nodes baked to model space
  int mixed_attributes = 0;    // normal/UV sets that only some primitives of a mesh have
  int dangling_attributes = 0; // normal/UV sets whose indices point past their values
  int dropped_morphs = 0;      // meshes whose primitives disagree on the morph target count
  int mirrored = 0;            // mirrored mesh nodes (winding reversed)
  int in_between = 0;          // blend channels with in-between shapes
  int extra_skins = 0;         // meshes with more than one skin deformer
  int unknown_attributes = 0;  // vertex attributes the importer does not know, skipped
  int missing_materials = 0;   // primitives naming a material the file does not have
};

// One "N what happened" line per non-zero count, appended to notes.
void append_mesh_notes(const MeshImportNotes& counts, std::vector<std::string>& notes);

}  // namespace rigless
