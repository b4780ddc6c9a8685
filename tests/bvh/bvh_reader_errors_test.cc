// ReadBvh's errors: one line "<path>: line L: <problem>" for each kind of bad input.
#include <gtest/gtest.h>

#include "bvh/bvh_reader.h"
#include "bvh_test_takes.h"
#include "common/error.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::Replace;
using testing::TwoJointTake;

std::string ErrorOf(const std::string& text) {
  try {
    ParseBvh(text, "t.bvh");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BvhReaderErrorsTest, MissingFile) {
  const std::string path = testing::TempDir() + "/absent.bvh";
  try {
    ReadBvh(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open for reading (missing or unreadable)");
  }
}

TEST(BvhReaderErrorsTest, NoHierarchy) {
  EXPECT_EQ(ErrorOf(""), "t.bvh: line 1: empty file (no HIERARCHY)");
  EXPECT_EQ(ErrorOf("\n\nROOT Hips\n{\n}\n"),
            "t.bvh: line 3: no HIERARCHY: the file starts with 'ROOT'");
  EXPECT_EQ(ErrorOf("HIERARCHY\nMOTION\nFrames: 1\n"), "t.bvh: line 2: no ROOT joint in HIERARCHY");
}

TEST(BvhReaderErrorsTest, UnknownChannel) {
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "Zrotation Xrotation Yrotation\n    End",
                            "Zrotation Xrot Yrotation\n    End")),
            "t.bvh: line 9: unknown channel 'Xrot' for joint 'Arm'");
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "CHANNELS 3", "CHANNELS 7")),
            "t.bvh: line 9: bad CHANNELS count '7' for joint 'Arm'");
}

TEST(BvhReaderErrorsTest, ZeroFrames) {
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "Frames: 2", "Frames: 0")), "t.bvh: line 17: has 0 frames");
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "Frames: 2", "Frames: -3")),
            "t.bvh: line 17: bad frame count 'Frames: -3'");
}

TEST(BvhReaderErrorsTest, FrameCountThatLies) {
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "Frames: 2", "Frames: 3")),
            "t.bvh: truncated or 'Frames:' lies: Frames: 3 x 9 channels needs 27 numbers, found 18 "
            "(2 whole frames)");
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "Frames: 2", "Frames: 1")),
            "t.bvh: line 20: 'Frames:' lies: Frames: 1 x 9 channels needs 9 numbers, found 18");
  // One number missing from the last frame.
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "0 0 0 0 0 0 0 0 0\n", "0 0 0 0 0 0 0 0\n")),
            "t.bvh: truncated or 'Frames:' lies: Frames: 2 x 9 channels needs 18 numbers, found 17 "
            "(1 whole frames)");
  // A count far beyond what the file could hold must not allocate for it.
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "Frames: 2", "Frames: 100000000000")),
            "t.bvh: truncated or 'Frames:' lies: Frames: 100000000000 x 9 channels needs "
            "900000000000 numbers, found 18 (2 whole frames)");
}

TEST(BvhReaderErrorsTest, NanAndInfValues) {
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "0 0 0 0 0 0 0 0 0\n", "0 0 0 0 nan 0 0 0 0\n")),
            "t.bvh: line 20: NaN in frame 1, channel 'Hips Xrotation'");
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "10 20 30 90 0 0 0 0 0", "10 20 30 90 0 0 0 -inf 0")),
            "t.bvh: line 19: inf in frame 0, channel 'Arm Xrotation'");
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "10 20 30 90 0 0 0 0 0", "10 20 30 90 0 0 0 1.#QNAN 0")),
            "t.bvh: line 19: '1.#QNAN' is not a number (frame 0, channel 'Arm Xrotation')");
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "OFFSET 1 0 0", "OFFSET 1 nan 0")),
            "t.bvh: line 8: an OFFSET value is not finite ('nan')");
}

TEST(BvhReaderErrorsTest, BadFrameTime) {
  const std::string expected_tail = " (a frame rate of 0 or infinity)";
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "Frame Time: 0.04", "Frame Time: 0")),
            "t.bvh: line 18: Frame Time must be a positive, finite number of seconds, got '0'" +
                expected_tail);
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "Frame Time: 0.04", "Frame Time: -0.04")),
            "t.bvh: line 18: Frame Time must be a positive, finite number of seconds, got '-0.04'" +
                expected_tail);
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "Frame Time: 0.04", "Frame Time: inf")),
            "t.bvh: line 18: Frame Time must be a positive, finite number of seconds, got 'inf'" +
                expected_tail);
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "Frame Time: 0.04", "Frame Time: fast")),
            "t.bvh: line 18: bad 'Frame Time: fast'");
}

TEST(BvhReaderErrorsTest, DuplicateJointNames) {
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "JOINT Arm", "JOINT Hips")),
            "t.bvh: line 6: duplicate joint name 'Hips'");
}

TEST(BvhReaderErrorsTest, SeveralRoots) {
  const std::string two_roots = Replace(TwoJointTake(), "MOTION",
                                        "ROOT Other\n{\n  OFFSET 0 0 0\n}\nMOTION");
  EXPECT_EQ(ErrorOf(two_roots),
            "t.bvh: line 16: several ROOT joints ('Other' after 'Hips'); only one skeleton per "
            "file is supported");
}

TEST(BvhReaderErrorsTest, TruncatedFile) {
  const std::string text = TwoJointTake();
  EXPECT_EQ(ErrorOf(text.substr(0, text.find("    }"))),
            "t.bvh: line 13: truncated: end of file inside joint 'Arm_End' (missing '}')");
  EXPECT_EQ(ErrorOf(text.substr(0, text.find("MOTION"))), "t.bvh: line 16: truncated: no MOTION section");
  EXPECT_EQ(ErrorOf(text.substr(0, text.find("Frame Time"))),
            "t.bvh: line 18: expected 'Frame Time:', got ''");
  EXPECT_EQ(ErrorOf(text.substr(0, text.find("OFFSET 1 0 0") + 9)),
            "t.bvh: line 8: truncated: expected an OFFSET value");
  EXPECT_EQ(ErrorOf(Replace(text, "OFFSET 0 2 0", "")), "t.bvh: line 13: joint 'Arm_End' has no OFFSET");
}

TEST(BvhReaderErrorsTest, MisplacedKeywords) {
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "OFFSET 0 2 0", "OFFSET 0 2 0 CHANNELS 1 Xrotation")),
            "t.bvh: line 12: End Site of 'Arm_End' cannot have CHANNELS");
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "JOINT Arm\n  {", "JOINT Arm\n  (")),
            "t.bvh: line 7: expected '{' after joint 'Arm', got '('");
  EXPECT_EQ(ErrorOf(Replace(TwoJointTake(), "OFFSET 1 0 0", "OFSET 1 0 0")),
            "t.bvh: line 8: unexpected 'OFSET' in joint 'Arm'");
}

}  // namespace
}  // namespace mdvae
