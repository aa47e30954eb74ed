#include "skeleton.h"

#include <cmath>
#include <unordered_set>

namespace rigless {

int Skeleton::find(const std::string& name) const {
  for (int i = 0; i < joint_count(); ++i)
    if (names[i] == name) return i;
  return -1;
}

std::vector<int> Skeleton::children(int joint) const {
  std::vector<int> out;
  for (int i = 0; i < joint_count(); ++i)
    if (parents[i] == joint) out.push_back(i);
  return out;
}

static bool finite(const Transform& t) {
  return t.translation.allFinite() && t.rotation.coeffs().allFinite() && t.scale.allFinite();
}

Status Skeleton::validate() const {
  const size_t n = names.size();
  if (n == 0) return Status::error("skeleton has no joints");
  if (parents.size() != n || rest_local.size() != n) return Status::error("skeleton arrays differ in size");
  std::unordered_set<std::string> seen;
  for (size_t i = 0; i < n; ++i) {
    if (parents[i] < -1 || parents[i] >= static_cast<int>(i))
      return Status::error("joint '" + names[i] + "' has parent " + std::to_string(parents[i]) +
                           ": parents must come before children (cyclic or out of order)");
    if (!finite(rest_local[i])) return Status::error("joint '" + names[i] + "' has a non-finite rest transform");
    if (!seen.insert(names[i]).second) return Status::error("joint name '" + names[i] + "' is used twice");
  }
  return Status::success();
}

}  // namespace rigless
