#include "obj.h"
namespace rigless {
Status import_obj(const std::string&, Asset&) { return Status::error("OBJ import: not built yet"); }
Status export_obj(const Mesh&, std::string&) { return Status::error("OBJ export: not built yet"); }
}
