#include "fitting/internal/builtin_joint_maps.h"

#include <algorithm>
#include <set>

#include "common/error.h"
#include "common/printable_text.h"
#include "kernels/joint_names.h"

namespace mdvae {
namespace {

// Left-side entries; the right side mirrors them by swapping the name parts.
struct Side { const char* left; const char* right; };

JointMap Mirrored(const std::string& name,
                  const std::vector<JointMapEntry>& centre,
                  const std::vector<std::pair<Side, JointMapEntry>>& sided) {
  JointMap m;
  m.name = name;
  m.entries = centre;
  for (const auto& [side, e] : sided) {
    JointMapEntry l = e, r = e;
    l.bvh_joint = side.left;
    r.bvh_joint = side.right;
    const std::string body = e.body_joint;  // "left_*"
    r.body_joint = "right_" + body.substr(5);
    m.entries.push_back(l);
    m.entries.push_back(r);
  }
  return m;
}

JointMap Bandai() {
  // joint_Root is the floor projection (not a body joint). Hips is the pelvis
  // root, 2 cm above the hip joints (SMPL's pelvis sits ~9 cm above them): a
  // lower weight keeps it from pulling the hips up. UpperLeg_* are the hip
  // joints, Foot_* the ankles, Toes_* the balls of the feet (SMPL *_foot).
  return Mirrored("bandai",
                  {{"Hips", "pelvis", 0.5}, {"Spine", "spine1", 1.0}, {"Chest", "spine3", 1.0},
                   {"Neck", "neck", 1.0}, {"Head", "head", 1.0}},
                  {{{"Shoulder_L", "Shoulder_R"}, {"", "left_collar", 0.5}},
                   {{"UpperArm_L", "UpperArm_R"}, {"", "left_shoulder", 1.0}},
                   {{"LowerArm_L", "LowerArm_R"}, {"", "left_elbow", 1.0}},
                   {{"Hand_L", "Hand_R"}, {"", "left_wrist", 1.0}},
                   {{"UpperLeg_L", "UpperLeg_R"}, {"", "left_hip", 1.0}},
                   {{"LowerLeg_L", "LowerLeg_R"}, {"", "left_knee", 1.0}},
                   {{"Foot_L", "Foot_R"}, {"", "left_ankle", 1.0}},
                   {{"Toes_L", "Toes_R"}, {"", "left_foot", 1.0}}});
}

JointMap Cmu() {
  // lowerback sits on Hips, lowerneck and Left/RightCollar on Chest2 (zero
  // offsets): they add no position of their own and are left out. LeftHip is
  // the hip joint (LHipJoint, at the pelvis, carries the offset), LeftToe the
  // ball of the foot.
  return Mirrored("cmu",
                  {{"Hips", "pelvis", 1.0}, {"Chest", "spine1", 0.5}, {"Chest2", "spine3", 0.5},
                   {"Neck", "neck", 1.0}, {"Head", "head", 1.0}},
                  {{{"LeftShoulder", "RightShoulder"}, {"", "left_shoulder", 1.0}},
                   {{"LeftElbow", "RightElbow"}, {"", "left_elbow", 1.0}},
                   {{"LeftWrist", "RightWrist"}, {"", "left_wrist", 1.0}},
                   {{"LeftHip", "RightHip"}, {"", "left_hip", 1.0}},
                   {{"LeftKnee", "RightKnee"}, {"", "left_knee", 1.0}},
                   {{"LeftAnkle", "RightAnkle"}, {"", "left_ankle", 1.0}},
                   {{"LeftToe", "RightToe"}, {"", "left_foot", 1.0}}});
}

JointMap Cmu3dsMax() {
  // cgspeed's names shift by one along the arm: LeftShoulder is the clavicle
  // root (on Spine1, zero offset), LeftArm the shoulder joint, LeftForeArm the
  // elbow. Neck sits on Spine1; Neck1 is the neck joint proper.
  return Mirrored("cmu_3dsmax",
                  {{"Hips", "pelvis", 1.0}, {"Spine", "spine1", 0.5}, {"Spine1", "spine3", 0.5},
                   {"Neck1", "neck", 1.0}, {"Head", "head", 1.0}},
                  {{{"LeftArm", "RightArm"}, {"", "left_shoulder", 1.0}},
                   {{"LeftForeArm", "RightForeArm"}, {"", "left_elbow", 1.0}},
                   {{"LeftHand", "RightHand"}, {"", "left_wrist", 1.0}},
                   {{"LeftUpLeg", "RightUpLeg"}, {"", "left_hip", 1.0}},
                   {{"LeftLeg", "RightLeg"}, {"", "left_knee", 1.0}},
                   {{"LeftFoot", "RightFoot"}, {"", "left_ankle", 1.0}},
                   {{"LeftToeBase", "RightToeBase"}, {"", "left_foot", 1.0}}});
}

JointMap CmuDaz() {
  // cgspeed's "Daz-friendly" CMU rig: hip (the root) sits 2.6 cm below the hip joints and
  // r/lButtock at it, so neither is mapped; r/lThigh are the hip joints, r/lShin the knees,
  // r/lFoot the ankles (the rig has no toes, so SMPL's *_foot stays free). abdomen is about
  // where SMPL's spine1 is, chest between spine2 and spine3 (half weight on spine2).
  return Mirrored("cmu_daz",
                  {{"abdomen", "spine1", 0.5}, {"chest", "spine2", 0.5}, {"neck", "neck", 1.0},
                   {"head", "head", 1.0}},
                  {{{"lCollar", "rCollar"}, {"", "left_collar", 0.5}},
                   {{"lShldr", "rShldr"}, {"", "left_shoulder", 1.0}},
                   {{"lForeArm", "rForeArm"}, {"", "left_elbow", 1.0}},
                   {{"lHand", "rHand"}, {"", "left_wrist", 1.0}},
                   {{"lThigh", "rThigh"}, {"", "left_hip", 1.0}},
                   {{"lShin", "rShin"}, {"", "left_knee", 1.0}},
                   {{"lFoot", "rFoot"}, {"", "left_ankle", 1.0}}});
}

JointMap Smpl() {
  JointMap m;
  m.name = "smpl";
  const auto& names = SmplJointNames();
  for (int j = 0; j < kNumBodyJoints; ++j) m.entries.push_back({names[j], names[j], 1.0});
  return m;
}

}  // namespace

const std::vector<JointMap>& BuiltinJointMaps() {
  static const std::vector<JointMap> maps = {Bandai(), Cmu(), Cmu3dsMax(), CmuDaz(), Smpl()};
  return maps;
}

double JointMapOverlap(const JointMap& map, const std::vector<std::string>& bvh_names) {
  const std::set<std::string> present(bvh_names.begin(), bvh_names.end());
  int hits = 0;
  for (const auto& e : map.entries) hits += present.count(e.bvh_joint) > 0;
  return map.entries.empty() ? 0.0 : static_cast<double>(hits) / map.entries.size();
}

const JointMap& SelectBuiltinJointMap(const std::vector<std::string>& bvh_names,
                                      const std::string& take_where) {
  const JointMap* best = nullptr;
  double best_overlap = 0.0;
  size_t best_hits = 0;
  for (const auto& map : BuiltinJointMaps()) {
    const double overlap = JointMapOverlap(map, bvh_names);
    const size_t hits = static_cast<size_t>(overlap * map.entries.size() + 0.5);
    if (overlap >= 0.8 - 1e-12 &&
        (best == nullptr || overlap > best_overlap || (overlap == best_overlap && hits > best_hits))) {
      best = &map;
      best_overlap = overlap;
      best_hits = hits;
    }
  }
  if (best != nullptr) return *best;
  std::set<std::string> known;
  for (const auto& map : BuiltinJointMaps()) {
    for (const auto& e : map.entries) known.insert(e.bvh_joint);
  }
  std::vector<std::string> unknown;
  for (const auto& n : bvh_names) {
    if (known.count(n) == 0) unknown.push_back(n);
  }
  // A rig may have thousands of joints: name a few, count the rest.
  std::string unmapped = unknown.empty() ? "(none; too few of any one map's joints)" : JoinBounded(unknown, 8);
  throw MakeError(take_where, "no built-in joint map fits this rig (pass --joint_map MAP.json); "
                              "unmapped BVH joints: ", unmapped);
}

}  // namespace mdvae
