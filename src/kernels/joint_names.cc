#include "kernels/joint_names.h"

#include <algorithm>

namespace mdvae {

const std::vector<std::string>& SmplJointNames() {
  static const std::vector<std::string> names = {
      "pelvis",      "left_hip",       "right_hip",      "spine1",      "left_knee",
      "right_knee",  "spine2",         "left_ankle",     "right_ankle", "spine3",
      "left_foot",   "right_foot",     "neck",           "left_collar", "right_collar",
      "head",        "left_shoulder",  "right_shoulder", "left_elbow",  "right_elbow",
      "left_wrist",  "right_wrist",    "left_hand",      "right_hand"};
  return names;
}

const std::vector<int64_t>& SmplParents() {
  static const std::vector<int64_t> parents = {-1, 0,  0,  0,  1,  2,  3,  4,  5,  6,  7,  8,
                                               9,  9,  9,  12, 13, 14, 16, 17, 18, 19, 20, 21};
  return parents;
}

int SmplJointIndex(const std::string& name) {
  const auto& names = SmplJointNames();
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

}  // namespace mdvae
