#include "samples.h"
namespace rigless {
std::vector<std::string> sample_names() { return {"walk", "mannequin"}; }
Status make_sample(const std::string& name, Asset&) { return Status::error("sample '" + name + "': not built yet"); }
}
