// Joint hierarchy with rest pose. Joints are stored parents-first (parents[i] < i), so one
// forward pass computes world transforms.
#pragma once
#include <string>
#include <vector>

#include "status.h"
#include "transform.h"

namespace rigless {

struct Skeleton {
  std::vector<std::string> names;     // #J joint names, exactly as in the source file
  std::vector<int> parents;           // #J parent index, -1 for a root; parents[i] < i
  std::vector<Transform> rest_local;  // #J rest transform, local (relative to parent)

  int joint_count() const { return static_cast<int>(names.size()); }
  int find(const std::string& name) const;  // index or -1
  std::vector<int> children(int joint) const;

  // Checks sizes, parent order (which also rules out cycles), finite values, unique names.
  Status validate() const;
};

}  // namespace rigless
