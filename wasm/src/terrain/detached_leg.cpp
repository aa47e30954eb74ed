#include "detached_leg.h"

#include <algorithm>
#include <cmath>

#include "../core/fk.h"
#include "leg_bend.h"

namespace rigless {
void place_detached_leg(const Skeleton& sk, const Leg& leg, const Vec3& target, const Quat& rotation,
                        std::vector<Transform>& local, std::vector<Mat4>& model) {
  local_to_model(sk, local, model);
  // The foot: its local translation and rotation under its own parent.
  const int fp = sk.parents[leg.ankle];
  const Mat4 parent = fp < 0 ? Mat4::Identity() : model[fp];
  local[leg.ankle].translation = (parent.inverse() * target.homogeneous()).head<3>();
  set_model_rotation(sk, model, leg.ankle, rotation, local);
  local_to_model(sk, local, model);
  reach_two_bone(sk, leg, leg.shin_end_local, target, local, model);
}

}  // namespace rigless
