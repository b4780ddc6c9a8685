// ReadBvh / ParseBvh: structure, channel layouts, whitespace tolerance.
#include "bvh/bvh_reader.h"

#include <gtest/gtest.h>

#include <fstream>

#include "bvh_test_takes.h"
#include "common/atomic_file.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::Replace;
using testing::TwoJointTake;

TEST(BvhReaderTest, ReadsHierarchyChannelsAndFrames) {
  const BvhClip clip = ParseBvh(TwoJointTake(), "t.bvh");
  ASSERT_EQ(clip.num_joints(), 3);
  EXPECT_EQ(clip.joints[0].name, "Hips");
  EXPECT_EQ(clip.joints[0].parent, -1);
  EXPECT_EQ(clip.joints[1].name, "Arm");
  EXPECT_EQ(clip.joints[1].parent, 0);
  EXPECT_EQ(clip.joints[2].name, "Arm_End");
  EXPECT_EQ(clip.joints[2].parent, 1);
  EXPECT_TRUE(clip.joints[2].end_site);
  EXPECT_FALSE(clip.joints[1].end_site);
  EXPECT_TRUE(clip.joints[2].channels.empty());
  EXPECT_EQ(clip.joints[1].offset, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(clip.joints[2].offset, Eigen::Vector3d(0, 2, 0));
  const std::vector<BvhChannel> root{BvhChannel::kXposition, BvhChannel::kYposition,
                                     BvhChannel::kZposition, BvhChannel::kZrotation,
                                     BvhChannel::kXrotation, BvhChannel::kYrotation};
  EXPECT_EQ(clip.joints[0].channels, root);
  const std::vector<BvhChannel> arm{BvhChannel::kZrotation, BvhChannel::kXrotation,
                                    BvhChannel::kYrotation};
  EXPECT_EQ(clip.joints[1].channels, arm);
  EXPECT_EQ(clip.num_channels(), 9);
  EXPECT_EQ(clip.ChannelStarts(), (std::vector<int>{0, 6, 9}));
  ASSERT_EQ(clip.num_frames(), 2);
  ASSERT_EQ(clip.frames.cols(), 9);
  EXPECT_EQ(clip.frames(0, 0), 10);
  EXPECT_EQ(clip.frames(0, 2), 30);
  EXPECT_EQ(clip.frames(0, 3), 90);
  EXPECT_EQ(clip.frames(1, 3), 0);
  EXPECT_DOUBLE_EQ(clip.frame_time, 0.04);
  EXPECT_DOUBLE_EQ(clip.fps(), 25.0);
  EXPECT_EQ(clip.JointIndex("Arm"), 1);
  EXPECT_EQ(clip.JointIndex("Arm_End"), 2);
  EXPECT_EQ(clip.JointIndex("Leg"), -1);
  EXPECT_EQ(clip.ChannelLabel(4), "Hips Xrotation");
  EXPECT_EQ(clip.ChannelLabel(8), "Arm Yrotation");
}

TEST(BvhReaderTest, ToleratesCrlfTabsAndExtraWhitespace) {
  std::string messy;
  for (char c : TwoJointTake()) {
    if (c == '\n') messy += " \t\r\n\r\n";
    else if (c == ' ') messy += " \t  ";
    else messy += c;
  }
  messy = "\xEF\xBB\xBF" + messy;  // and a UTF-8 byte order mark
  const BvhClip a = ParseBvh(TwoJointTake(), "a.bvh");
  const BvhClip b = ParseBvh(messy, "b.bvh");
  ASSERT_EQ(b.num_joints(), a.num_joints());
  for (int j = 0; j < a.num_joints(); ++j) {
    EXPECT_EQ(b.joints[j].name, a.joints[j].name);
    EXPECT_EQ(b.joints[j].channels, a.joints[j].channels);
    EXPECT_EQ(b.joints[j].offset, a.joints[j].offset);
  }
  EXPECT_EQ(b.frames, a.frames);
  EXPECT_EQ(b.frame_time, a.frame_time);
}

TEST(BvhReaderTest, ReadsAFileFromDisk) {
  const std::string path = testing::TempDir() + "/take.bvh";
  std::string crlf;
  for (char c : TwoJointTake()) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  WriteFileAtomically(path, crlf);
  const BvhClip clip = ReadBvh(path);
  EXPECT_EQ(clip.num_joints(), 3);
  EXPECT_EQ(clip.frames(0, 1), 20);
}

TEST(BvhReaderTest, ThreeChannelPositionOnlyAndRotationOnlyJoints) {
  const std::string text =
      "HIERARCHY\nROOT Base\n{\n OFFSET 1 2 3\n CHANNELS 3 Xposition Yposition Zposition\n"
      " JOINT Mid\n {\n  OFFSET 0 1 0\n  CHANNELS 3 Xrotation Yrotation Zrotation\n"
      "  JOINT Tip\n  {\n   OFFSET 0 1 0\n   CHANNELS 2 Yposition Zrotation\n"
      "   End Site\n   {\n    OFFSET 0 0 1\n   }\n  }\n }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.5\n+1.5 -2 3e1 4 5 6 7 8\n";
  const BvhClip clip = ParseBvh(text, "t.bvh");
  ASSERT_EQ(clip.num_joints(), 4);
  EXPECT_EQ(clip.joints[0].channels.size(), 3u);
  EXPECT_EQ(clip.joints[2].channels,
            (std::vector<BvhChannel>{BvhChannel::kYposition, BvhChannel::kZrotation}));
  EXPECT_EQ(clip.joints[3].name, "Tip_End");
  EXPECT_EQ(clip.frames.row(0), (Eigen::RowVectorXd(8) << 1.5, -2, 30, 4, 5, 6, 7, 8).finished());
  EXPECT_DOUBLE_EQ(clip.fps(), 2.0);
}

TEST(BvhReaderTest, NamesWithSpacesAndBraceOnTheNameLine) {
  const std::string text =
      "HIERARCHY\nROOT Left Hip {\n OFFSET 0 0 0\n CHANNELS 1 Zrotation\n"
      " End Site {\n  OFFSET 1 0 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 1\n5\n";
  const BvhClip clip = ParseBvh(text, "t.bvh");
  ASSERT_EQ(clip.num_joints(), 2);
  EXPECT_EQ(clip.joints[0].name, "Left Hip");
  EXPECT_EQ(clip.joints[1].name, "Left Hip_End");
  EXPECT_EQ(clip.frames(0, 0), 5);
}

TEST(BvhReaderTest, NominalFpsRoundsFileFrameTimes) {
  BvhClip clip;
  clip.frame_time = 0.0333333;
  EXPECT_NEAR(clip.fps(), 30.00003, 1e-6);
  EXPECT_EQ(clip.nominal_fps(), 30.0);
  clip.frame_time = 0.0083333;
  EXPECT_EQ(clip.nominal_fps(), 120.0);
  clip.frame_time = 1.0 / 29.97;
  EXPECT_NEAR(clip.nominal_fps(), 29.97, 1e-9);  // not an integer rate: kept
}

TEST(BvhReaderTest, ReadsTheSampleTakesInTheRepository) {
  // data/mocap ships with the repository (see its README for the licences).
  const std::string dir = testing::SourceDir() + "/data/mocap/";
  const BvhClip walk = ReadBvh(dir + "dataset-1_walk_normal_001.bvh");
  EXPECT_EQ(walk.num_frames(), 195);
  EXPECT_EQ(walk.num_joints(), 27);
  EXPECT_EQ(walk.nominal_fps(), 30.0);
  const BvhClip cmu = ReadBvh(dir + "131_01.bvh");  // CRLF line ends
  EXPECT_EQ(cmu.num_frames(), 994);
  EXPECT_EQ(cmu.nominal_fps(), 120.0);
  EXPECT_EQ(cmu.joints[0].name, "Hips");
  EXPECT_EQ(cmu.joints[cmu.JointIndex("LeftShoulder")].channels,
            (std::vector<BvhChannel>{BvhChannel::kZrotation, BvhChannel::kXrotation,
                                     BvhChannel::kYrotation}));
}

}  // namespace
}  // namespace mdvae
