#include "bvh.h"
namespace rigless {
Status import_bvh(const std::string&, const BvhImportOptions&, Asset&) { return Status::error("BVH import: not built yet"); }
Status export_bvh(const Asset&, int, std::string&) { return Status::error("BVH export: not built yet"); }
}
