// JointMap: which BVH joint is fitted to which body joint, with a weight.
// JSON form (a file passed with --joint_map, docs/joint_maps.md):
//   {"name": "my_rig",
//    "joints": {"Hips": "pelvis", "LeftKnee": {"body": "left_knee", "weight": 0.5}}}
// Body joints are SMPL names of the 22 fitted body joints (kernels/joint_names.h).
#pragma once

#include <string>
#include <vector>

namespace mdvae {

struct JointMapEntry {
  std::string bvh_joint;   // BVH joint name as the file spells it
  std::string body_joint;  // SMPL joint name, one of joints 0..21
  double weight = 1.0;     // > 0; multiplies the joint's squared residual
};

struct JointMap {
  std::string name;  // "" when the file has none
  std::vector<JointMapEntry> entries;
};

// Parses the JSON text; `where` names it in errors. Throws mdvae::Error("<where>: ...")
// for malformed JSON, a missing/empty "joints" object, unknown keys, a non-positive
// weight or a repeated BVH joint.
JointMap ParseJointMap(const std::string& json_text, const std::string& where);
JointMap ReadJointMap(const std::string& path);
// JSON text that ParseJointMap reads back to `map`.
std::string JointMapToJson(const JointMap& map);

// A map bound to one take's joints and the body's joints.
struct ResolvedJointMap {
  std::string name;
  std::vector<std::string> bvh_names;  // [M]
  std::vector<int> bvh_joint;          // [M] index into BvhClip::joints
  std::vector<int> body_joint;         // [M] 0..21
  std::vector<double> weight;          // [M]
  int size() const { return static_cast<int>(bvh_joint.size()); }
};

// Binds `map` to the take's joint names. Every entry must exist unless
// `skip_missing_bvh` (built-in maps matched by overlap). Throws
// "<map_where>: BVH joint 'X' is not in <take_where>" or
// "<map_where>: unknown body joint 'y' (for BVH joint 'X'); use one of the 22 SMPL body joints".
ResolvedJointMap ResolveJointMap(const JointMap& map, const std::vector<std::string>& bvh_names,
                                 const std::string& map_where, const std::string& take_where,
                                 bool skip_missing_bvh = false);

}  // namespace mdvae
