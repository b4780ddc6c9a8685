#include "fitting/joint_map.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "fitting/internal/builtin_joint_maps.h"
#include "test_support.h"

namespace mdvae {
namespace {

// Joint names as the rigs' files spell them (input data for selection).
const std::vector<std::string> kBandaiNames = {
    "joint_Root", "Hips",       "Spine",      "Chest",      "Neck",       "Head",
    "Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L",     "Shoulder_R", "UpperArm_R",
    "LowerArm_R", "Hand_R",     "UpperLeg_L", "LowerLeg_L", "Foot_L",     "Toes_L",
    "UpperLeg_R", "LowerLeg_R", "Foot_R",     "Toes_R"};
const std::vector<std::string> kCmuNames = {
    "Hips",      "LHipJoint",   "LeftHip",   "LeftKnee",  "LeftAnkle",   "LeftToe",
    "RHipJoint", "RightHip",    "RightKnee", "RightAnkle", "RightToe",   "lowerback",
    "Chest",     "Chest2",      "lowerneck", "Neck",      "Head",        "LeftCollar",
    "LeftShoulder", "LeftElbow", "LeftWrist", "lhand",    "LFingers",    "LThumb",
    "RightCollar", "RightShoulder", "RightElbow", "RightWrist", "rhand", "RFingers", "RThumb"};
const std::vector<std::string> kCgspeedNames = {
    "Hips", "LHipJoint", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RHipJoint",
    "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase", "LowerBack", "Spine", "Spine1",
    "Neck", "Neck1", "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
    "LeftFingerBase", "LeftHandIndex1", "LThumb", "RightShoulder", "RightArm", "RightForeArm",
    "RightHand", "RightFingerBase", "RightHandIndex1", "RThumb"};

std::string BodyOf(const ResolvedJointMap& r, const std::string& bvh) {
  for (int i = 0; i < r.size(); ++i) {
    if (r.bvh_names[i] == bvh) return std::to_string(r.body_joint[i]);
  }
  return "none";
}

TEST(BuiltinJointMaps, SelectsEachRigByName) {
  EXPECT_EQ(SelectBuiltinJointMap(kBandaiNames, "a.bvh").name, "bandai");
  EXPECT_EQ(SelectBuiltinJointMap(kCmuNames, "b.bvh").name, "cmu");
  EXPECT_EQ(SelectBuiltinJointMap(kCgspeedNames, "c.bvh").name, "cmu_3dsmax");
  std::vector<std::string> smpl = {"pelvis", "left_hip", "right_hip", "spine1", "left_knee",
      "right_knee", "spine2", "left_ankle", "right_ankle", "spine3", "left_foot", "right_foot",
      "neck", "left_collar", "right_collar", "head", "left_shoulder", "right_shoulder",
      "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hand", "right_hand"};
  EXPECT_EQ(SelectBuiltinJointMap(smpl, "d.bvh").name, "smpl");
  // cgspeed's Daz-friendly rig (fingers and eyes unmapped).
  const std::vector<std::string> daz = {"hip", "abdomen", "chest", "neck", "head", "leftEye", "rightEye",
      "rCollar", "rShldr", "rForeArm", "rHand", "rThumb1", "rIndex1", "lCollar", "lShldr", "lForeArm",
      "lHand", "rButtock", "rThigh", "rShin", "rFoot", "lButtock", "lThigh", "lShin", "lFoot"};
  const JointMap& daz_map = SelectBuiltinJointMap(daz, "e.bvh");
  EXPECT_EQ(daz_map.name, "cmu_daz");
  const ResolvedJointMap resolved = ResolveJointMap(daz_map, daz, "cmu_daz", "e.bvh");
  EXPECT_EQ(resolved.size(), 18);  // 4 centre joints + 7 per side; no toes, no root
  EXPECT_EQ(BodyOf(resolved, "lThigh"), std::to_string(1));   // SMPL left_hip
  EXPECT_EQ(BodyOf(resolved, "rShin"), std::to_string(5));    // right_knee
  EXPECT_EQ(BodyOf(resolved, "hip"), "none");
}

TEST(BuiltinJointMaps, AnatomicalCorrespondence) {
  const auto bandai = ResolveJointMap(SelectBuiltinJointMap(kBandaiNames, "a"), kBandaiNames,
                                      "bandai", "a");
  EXPECT_EQ(BodyOf(bandai, "Hips"), "0");
  EXPECT_EQ(BodyOf(bandai, "UpperLeg_L"), "1");   // left_hip
  EXPECT_EQ(BodyOf(bandai, "LowerLeg_R"), "5");   // right_knee
  EXPECT_EQ(BodyOf(bandai, "Toes_L"), "10");      // left_foot
  EXPECT_EQ(BodyOf(bandai, "UpperArm_L"), "16");  // left_shoulder
  EXPECT_EQ(BodyOf(bandai, "Hand_R"), "21");      // right_wrist
  EXPECT_EQ(BodyOf(bandai, "joint_Root"), "none");
  const auto cmu = ResolveJointMap(SelectBuiltinJointMap(kCmuNames, "b"), kCmuNames, "cmu", "b");
  EXPECT_EQ(BodyOf(cmu, "LeftHip"), "1");
  EXPECT_EQ(BodyOf(cmu, "LHipJoint"), "none");   // sits on the pelvis
  EXPECT_EQ(BodyOf(cmu, "RightToe"), "11");
  EXPECT_EQ(BodyOf(cmu, "LeftShoulder"), "16");
  const auto cg = ResolveJointMap(SelectBuiltinJointMap(kCgspeedNames, "c"), kCgspeedNames,
                                  "cg", "c");
  EXPECT_EQ(BodyOf(cg, "LeftShoulder"), "none");  // the clavicle root
  EXPECT_EQ(BodyOf(cg, "LeftArm"), "16");
  EXPECT_EQ(BodyOf(cg, "RightForeArm"), "19");
}

TEST(BuiltinJointMaps, ToleratesAFewMissingJoints) {
  std::vector<std::string> names = kBandaiNames;
  names.erase(names.begin() + 5);  // Head
  names.erase(names.begin() + 4);  // Neck
  const JointMap& map = SelectBuiltinJointMap(names, "a.bvh");
  EXPECT_EQ(map.name, "bandai");
  EXPECT_EQ(ResolveJointMap(map, names, "bandai", "a.bvh", true).size(), 19);
}

TEST(BuiltinJointMaps, UnknownRigListsUnmappedNamesOnOneLine) {
  const std::vector<std::string> names = {"Hips", "Thigh.L", "Shin.L", "Spine"};
  try {
    SelectBuiltinJointMap(names, "x.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "x.bvh: no built-in joint map fits this rig (pass --joint_map MAP.json); "
              "unmapped BVH joints: Thigh.L, Shin.L");
  }
  // A rig of thousands of unknown joints names eight and counts the rest.
  std::vector<std::string> many;
  for (int i = 0; i < 5000; ++i) many.push_back("Bone" + std::to_string(i));
  try {
    SelectBuiltinJointMap(many, "big.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Bone0, Bone1, Bone2, Bone3, Bone4, Bone5, Bone6, Bone7, … and 4992 more"),
              std::string::npos) << e.what();
  }
}

TEST(JointMap, ParsesStringsAndObjectsAndRoundTrips) {
  const JointMap m = ParseJointMap(
      "{ \"name\": \"rig\", \"joints\": {\n \"Hips\": \"pelvis\",\n"
      " \"LKnee\": {\"body\": \"left_knee\", \"weight\": 0.25}, \"RKnee\": \"right_knee\"} }",
      "m.json");
  EXPECT_EQ(m.name, "rig");
  ASSERT_EQ(m.entries.size(), 3u);
  EXPECT_EQ(m.entries[1].bvh_joint, "LKnee");
  EXPECT_EQ(m.entries[1].body_joint, "left_knee");
  EXPECT_DOUBLE_EQ(m.entries[1].weight, 0.25);
  EXPECT_DOUBLE_EQ(m.entries[2].weight, 1.0);
  const JointMap back = ParseJointMap(JointMapToJson(m), "back");
  ASSERT_EQ(back.entries.size(), 3u);
  EXPECT_EQ(back.name, "rig");
  EXPECT_DOUBLE_EQ(back.entries[1].weight, 0.25);
  EXPECT_EQ(back.entries[2].body_joint, "right_knee");
}

using testing::ErrorOf;

TEST(JointMap, ErrorsNameTheProblem) {
  EXPECT_EQ(ErrorOf([] { ParseJointMap("{\"joints\": {\"A\": \"pelvis\"", "m.json"); }),
            "m.json: line 1: syntax error while parsing object - unexpected end of input; "
            "expected '}'");
  EXPECT_EQ(ErrorOf([] { ParseJointMap("{\n  \"joints\": {\n    \"A\": pelvis}}", "m.json"); }),
            "m.json: line 3: syntax error while parsing value - invalid literal; last read: "
            "'\"A\": p'");
  EXPECT_EQ(ErrorOf([] { ParseJointMap("{\"joints\": {\"A\": [1]}}", "m.json"); }),
            "m.json: joint 'A': value must be a body joint name or an object");
  // Found by fuzz/json_fuzzer: a number beyond double's range escaped as nlohmann's exception.
  EXPECT_EQ(ErrorOf([] { ParseJointMap("{\"joints\": {\"A\": {\"body\": \"pelvis\", \"weight\": 1E400}}}", "m.json"); }),
            "m.json: number overflow parsing '1E400'");
  EXPECT_EQ(ErrorOf([] { ParseJointMap("{\"name\": \"x\"}", "m.json"); }),
            "m.json: missing or empty \"joints\" object");
  EXPECT_EQ(ErrorOf([] { ParseJointMap("{\"joints\": {\"A\": {\"body\": \"pelvis\", \"weight\": -1}}}", "m.json"); }),
            "m.json: joint 'A': weight must be a positive number");
  EXPECT_EQ(ErrorOf([] { ParseJointMap("{\"joints\": {\"A\": \"pelvis\", \"A\": \"head\"}}", "m.json"); }),
            "m.json: repeated key 'A'");
  const JointMap bad_body = ParseJointMap("{\"joints\": {\"Hips\": \"hip_centre\"}}", "m.json");
  EXPECT_EQ(ErrorOf([&] { ResolveJointMap(bad_body, kCmuNames, "m.json", "t.bvh"); }),
            "m.json: unknown body joint 'hip_centre' (for BVH joint 'Hips'); use one of the 22 "
            "SMPL body joints (pelvis .. right_wrist)");
  const JointMap bad_bvh = ParseJointMap(
      "{\"joints\": {\"Hips\": \"pelvis\", \"Pelvis2\": \"spine1\"}}", "m.json");
  EXPECT_EQ(ErrorOf([&] { ResolveJointMap(bad_bvh, kCmuNames, "m.json", "t.bvh"); }),
            "m.json: BVH joint 'Pelvis2' is not in t.bvh");
  const JointMap hand = ParseJointMap("{\"joints\": {\"lhand\": \"left_hand\"}}", "m.json");
  EXPECT_NE(ErrorOf([&] { ResolveJointMap(hand, kCmuNames, "m.json", "t.bvh"); })
                .find("unknown body joint 'left_hand'"),
            std::string::npos);
}

}  // namespace
}  // namespace mdvae
