// WriteBvh: exact write -> read round trips, atomic output, refused clips.
#include "bvh/bvh_writer.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "bvh/bvh_forward_kinematics.h"
#include "bvh/bvh_reader.h"
#include "bvh_test_takes.h"
#include "common/error.h"
#include "test_support.h"

namespace mdvae {
namespace {

void ExpectSameClip(const BvhClip& a, const BvhClip& b) {
  ASSERT_EQ(a.num_joints(), b.num_joints());
  for (int j = 0; j < a.num_joints(); ++j) {
    EXPECT_EQ(a.joints[j].name, b.joints[j].name);
    EXPECT_EQ(a.joints[j].parent, b.joints[j].parent);
    EXPECT_EQ(a.joints[j].offset, b.joints[j].offset);
    EXPECT_EQ(a.joints[j].channels, b.joints[j].channels);
    EXPECT_EQ(a.joints[j].end_site, b.joints[j].end_site);
  }
  EXPECT_EQ(a.frame_time, b.frame_time);
  EXPECT_EQ(a.frames, b.frames);  // bit-exact: shortest round-trip printing
}

TEST(BvhWriterTest, RoundTripIsExact) {
  BvhClip clip = ParseBvh(testing::TwoJointTake(), "t.bvh");
  clip.frame_time = 1.0 / 120.0;
  clip.joints[1].offset = Eigen::Vector3d(1.0 / 3.0, -2.5e-7, 123456.789);
  clip.frames.setRandom();
  clip.frames *= 180.0;
  clip.frames(0, 0) = 1e-300;
  const std::string path = testing::TempDir() + "/out.bvh";
  WriteBvh(path, clip);
  ExpectSameClip(ReadBvh(path), clip);
  // No temporary left beside the output.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(BvhWriterTest, WritesTheExpectedText) {
  BvhClip clip = ParseBvh(testing::TwoJointTake(), "t.bvh");
  clip.frames.conservativeResize(1, 9);
  clip.frames(0, 8) = 0.25;
  EXPECT_EQ(SerializeBvh(clip, "x"),
            "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n"
            "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
            "\tJOINT Arm\n\t{\n\t\tOFFSET 1 0 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
            "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 2 0\n\t\t}\n\t}\n}\n"
            "MOTION\nFrames: 1\nFrame Time: 0.04\n10 20 30 90 0 0 0 0 0.25\n");
}

TEST(BvhWriterTest, ReordersJointsDepthFirstWithTheirColumns) {
  // Joints listed child-before-parent elsewhere in the vector: the file must
  // still be a valid hierarchy and the frames must follow their joints.
  BvhClip clip;
  clip.frame_time = 0.5;
  clip.joints.push_back({"Tip", 2, Eigen::Vector3d(0, 1, 0), {BvhChannel::kXrotation}, false});
  clip.joints.push_back({"Tip_End", 0, Eigen::Vector3d(0, 0, 1), {}, true});
  clip.joints.push_back({"Root", -1, Eigen::Vector3d(0, 0, 0),
                         {BvhChannel::kYposition, BvhChannel::kZrotation}, false});
  clip.frames.resize(1, 3);
  clip.frames << 90, 5, 0;  // Tip Xrotation 90, Root Yposition 5, Root Zrotation 0
  const BvhClip back = ParseBvh(SerializeBvh(clip, "x"), "x");
  ASSERT_EQ(back.num_joints(), 3);
  EXPECT_EQ(back.joints[0].name, "Root");
  EXPECT_EQ(back.joints[1].name, "Tip");
  EXPECT_EQ(back.frames.row(0), Eigen::RowVector3d(5, 0, 90));
  // Tip at (0,6,0); its End Site: + Rx(90) (0,0,1) = (0,-1,0) -> (0,5,0).
  EXPECT_NEAR((BvhForwardKinematics(back)[0].col(2) - Eigen::Vector3d(0, 5, 0)).norm(), 0, 1e-12);
}

std::string WriteError(const BvhClip& clip) {
  try {
    SerializeBvh(clip, "o.bvh");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BvhWriterTest, RefusesInconsistentClips) {
  const BvhClip good = ParseBvh(testing::TwoJointTake(), "t.bvh");
  BvhClip c = good;
  c.joints[1].parent = -1;
  EXPECT_EQ(WriteError(c), "o.bvh: several roots ('Hips', 'Arm'); BVH holds one skeleton");
  c = good;
  c.joints[2].channels = {BvhChannel::kXrotation};
  EXPECT_EQ(WriteError(c), "o.bvh: End Site 'Arm_End' has channels");
  c = good;
  c.frames.conservativeResize(2, 5);
  EXPECT_EQ(WriteError(c), "o.bvh: frames have 5 columns but the joints have 9 channels");
  c = good;
  c.frame_time = 0;
  EXPECT_EQ(WriteError(c), "o.bvh: frame_time must be positive and finite");
  c = good;
  c.frames(1, 1) = std::nan("");
  EXPECT_EQ(WriteError(c), "o.bvh: frames contain NaN or inf");
  c = good;
  c.joints[0].parent = 1;
  EXPECT_EQ(WriteError(c), "o.bvh: clip has no root joint");
  // A failed write leaves nothing behind.
  const std::string path = testing::TempDir() + "/bad.bvh";
  EXPECT_THROW(WriteBvh(path, c), Error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace mdvae
