#include "gltf.h"
namespace rigless {
Status import_gltf(const std::vector<uint8_t>&, Asset&) { return Status::error("glTF import: not built yet"); }
Status export_glb(const Asset&, int, std::vector<uint8_t>&) { return Status::error("GLB export: not built yet"); }
}
