#include "bvh/bvh_discontinuities.h"

#include <gtest/gtest.h>

#include "bvh/bvh_reader.h"
#include "common/error.h"

namespace mdvae {
namespace {

// Root (6 channels) -> Arm (OFFSET 0 10 0) -> End Site (OFFSET 10 0 0): a 20-unit body.
// Every frame walks the root 0.1 units along x; frames [0, reference) are instead a
// reference pose at the origin with the arm turned 90 degrees about z.
BvhClip WalkWithReferencePose(int frames, int reference) {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
      "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "  JOINT Arm\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
      "    End Site\n    {\n      OFFSET 10 0 0\n    }\n  }\n}\nMOTION\n";
  text += "Frames: " + std::to_string(frames) + "\nFrame Time: 0.008333333\n";
  for (int f = 0; f < frames; ++f) {
    if (f < reference) text += "0 0 0 0 0 0 90 0 0\n";
    else text += std::to_string(5.0 + 0.1 * f) + " 0 0 0 0 0 0 0 0\n";
  }
  return ParseBvh(text, "walk.bvh");
}

TEST(BvhDiscontinuities, AnInsertedReferencePoseIsCutOff) {
  const BvhClip clip = WalkWithReferencePose(50, 2);
  const BvhContinuousRange r = LongestContinuousRange(clip, 20.0, "walk.bvh");
  ASSERT_EQ(r.jumps.size(), 1u);
  EXPECT_EQ(r.jumps[0], 2);
  EXPECT_EQ(r.begin, 2);
  EXPECT_EQ(r.end, 50);
  const BvhClip kept = SliceBvhFrames(clip, r.begin, r.end);
  EXPECT_EQ(kept.num_frames(), 48);
  EXPECT_DOUBLE_EQ(kept.frames(0, 0), clip.frames(2, 0));
}

TEST(BvhDiscontinuities, SmoothMotionIsKeptWhole) {
  // 0.1 units per 1/120 s is 0.6 heights per second, and every step equals the median.
  const BvhContinuousRange r = LongestContinuousRange(WalkWithReferencePose(40, 0), 20.0, "walk.bvh");
  EXPECT_TRUE(r.jumps.empty());
  EXPECT_EQ(r.begin, 0);
  EXPECT_EQ(r.end, 40);
}

TEST(BvhDiscontinuities, TheLongestSegmentWinsWhenAJumpComesLate) {
  // Reference pose at 30..31 of 40: segments [0, 30), [30, 32), [32, 40).
  BvhClip clip = WalkWithReferencePose(40, 0);
  for (int f = 30; f < 32; ++f) {
    clip.frames.row(f).setZero();
    clip.frames(f, 6) = 90;
  }
  const BvhContinuousRange r = LongestContinuousRange(clip, 20.0, "walk.bvh");
  EXPECT_EQ(r.jumps, (std::vector<int>{30, 32}));
  EXPECT_EQ(r.begin, 0);
  EXPECT_EQ(r.end, 30);
}

TEST(BvhDiscontinuities, BadArgumentsAreRefusedWithTheTakeNamed) {
  const BvhClip clip = WalkWithReferencePose(10, 0);
  try {
    LongestContinuousRange(clip, 0.0, "walk.bvh");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("walk.bvh: skeleton height must be positive"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SliceBvhFrames(clip, 5, 5), Error);
  EXPECT_THROW(SliceBvhFrames(clip, 0, 11), Error);
}

}  // namespace
}  // namespace mdvae
