#include "skin_weights.h"

#include <algorithm>

namespace rigless {

bool strongest_four(std::vector<std::pair<float, int>>& influences, std::array<uint16_t, 4>& joints,
                    std::array<float, 4>& weights, bool& had_more) {
  std::stable_sort(influences.begin(), influences.end(), [](auto& a, auto& b) { return a.first > b.first; });
  had_more = influences.size() > 4;
  joints = {0, 0, 0, 0};
  weights = {0, 0, 0, 0};
  double sum = 0;
  for (size_t k = 0; k < influences.size() && k < 4; ++k) sum += influences[k].first;
  if (!(sum > 0)) return false;
  for (size_t k = 0; k < influences.size() && k < 4; ++k) {
    joints[k] = static_cast<uint16_t>(influences[k].second);
    weights[k] = static_cast<float>(influences[k].first / sum);
  }
  return true;
}

void bind_rigidly(int joint, const Mat4& joint_rest_model, int joint_count, Mesh& m, MeshImportNotes& notes) {
  if (joint < 0) {
    ++notes.baked;
    return;
  }
  ++notes.rigid;
  m.skin_joints.assign(m.positions.size(), {static_cast<uint16_t>(joint), 0, 0, 0});
  m.skin_weights.assign(m.positions.size(), {1, 0, 0, 0});
  m.inverse_bind.assign(joint_count, Mat4::Identity());
  m.inverse_bind[joint] = joint_rest_model.inverse();
}

}  // namespace rigless
