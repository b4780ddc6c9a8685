#include "motion/resample.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/rotations.h"
#include "motion_test_helpers.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;
using testing::MaxAbsDiff;
using testing::RandomSequence;


TEST(ResampleTest, IntegerRatioTakesEveryFourthFrameExactly) {
  // 123 frames at 120 Hz last 122/120 s: output frames at k/30 for k = 0..30.
  const MotionSequence s = RandomSequence(123, 120.0, 90, 11, 16);
  const MotionSequence r = ResampleSequence(s, 30.0);
  ASSERT_EQ(r.num_frames(), 31);
  const torch::Tensor every4 = torch::arange(0, 121, 4, torch::kInt64);
  EXPECT_TRUE(torch::equal(r.root_orient, s.root_orient.index_select(0, every4)));
  EXPECT_TRUE(torch::equal(r.pose_body, s.pose_body.index_select(0, every4)));
  EXPECT_TRUE(torch::equal(r.pose_hand, s.pose_hand.index_select(0, every4)));
  EXPECT_TRUE(torch::equal(r.trans, s.trans.index_select(0, every4)));
  EXPECT_TRUE(torch::equal(r.betas, s.betas));
  EXPECT_EQ(r.fps, 30.0);
  EXPECT_EQ(r.gender, "female");
}

TEST(ResampleTest, SameRateIsIdentity) {
  const MotionSequence s = RandomSequence(9, 30.0, 6, 12);
  const MotionSequence r = ResampleSequence(s, 30.0);
  EXPECT_TRUE(torch::equal(r.root_orient, s.root_orient));
  EXPECT_TRUE(torch::equal(r.pose_hand, s.pose_hand));
  EXPECT_TRUE(torch::equal(r.trans, s.trans));
}

// Every joint turns at a constant angular velocity about its own fixed axis (angles stay
// inside (0, pi) so axis-angle is unique) and trans moves linearly: resampled frames must
// lie exactly on these curves at times k / target.
MotionSequence ConstantVelocityMotion(int64_t n, double fps, int64_t hand_width) {
  torch::manual_seed(13);
  const int64_t joints = 22 + hand_width / 3;
  const torch::Tensor axes = torch::nn::functional::normalize(
      torch::randn({joints, 3}, kF64), torch::nn::functional::NormalizeFuncOptions().dim(1));
  const torch::Tensor t = torch::arange(n, kF64).reshape({n, 1, 1}) / fps;
  // angle(t) = 0.3 + 2.2 t (rad), t in [0, 1] -> within (0, 2.5].
  const torch::Tensor aa = axes.unsqueeze(0) * (0.3 + 2.2 * t);
  MotionSequence s;
  s.root_orient = aa.select(1, 0).contiguous();
  s.pose_body = aa.narrow(1, 1, 21).reshape({n, 63}).contiguous();
  if (hand_width > 0) s.pose_hand = aa.narrow(1, 22, hand_width / 3).reshape({n, hand_width}).contiguous();
  const torch::Tensor tt = t.reshape({n, 1});
  s.trans = torch::tensor({0.5, -1.0, 0.9}, kF64) + tt * torch::tensor({1.2, 0.4, -0.3}, kF64);
  s.betas = torch::zeros({10}, kF64);
  s.fps = fps;
  return s;
}

void ExpectOnCurves(const MotionSequence& r, const MotionSequence& expected) {
  ASSERT_EQ(r.num_frames(), expected.num_frames());
  EXPECT_LT(MaxAbsDiff(r.root_orient, expected.root_orient), 1e-12);
  EXPECT_LT(MaxAbsDiff(r.pose_body, expected.pose_body), 1e-12);
  EXPECT_LT(MaxAbsDiff(r.pose_hand, expected.pose_hand), 1e-12);
  EXPECT_LT(MaxAbsDiff(r.trans, expected.trans), 1e-12);
}

TEST(ResampleTest, FiftyToThirtyStaysOnTheGeodesicAndTransIsLinear) {
  // 1 s at 50 Hz (51 frames) -> 31 frames at 30 Hz, most between input frames.
  const MotionSequence s = ConstantVelocityMotion(51, 50.0, 90);
  const MotionSequence r = ResampleSequence(s, 30.0);
  ExpectOnCurves(r, ConstantVelocityMotion(31, 30.0, 90));
}

TEST(ResampleTest, TwentyFiveToThirtyUpsamples) {
  const MotionSequence s = ConstantVelocityMotion(26, 25.0, 6);
  const MotionSequence r = ResampleSequence(s, 30.0);
  ExpectOnCurves(r, ConstantVelocityMotion(31, 30.0, 6));
}

TEST(ResampleTest, OutputStopsAtTheLastInputTime) {
  // 10 frames at 50 Hz end at 0.18 s: 30 Hz frames at 0, 1/30, ..., 5/30 (0.1667).
  EXPECT_EQ(ResampleSequence(RandomSequence(10, 50.0, 0, 14), 30.0).num_frames(), 6);
  EXPECT_EQ(ResampleSequence(RandomSequence(1, 50.0, 0, 14), 30.0).num_frames(), 1);
}

TEST(ResampleTest, SlerpTakesTheShortestPath) {
  // +170 deg and -170 deg about z are 20 deg apart through 180 deg; the midpoint is
  // the half turn about z, not the identity a naive interpolation would give.
  MotionSequence s = RandomSequence(2, 1.0, 0, 15);
  const double a = 170.0 * M_PI / 180.0;
  s.root_orient = torch::tensor({0.0, 0.0, a, 0.0, 0.0, -a}, kF64).reshape({2, 3});
  const MotionSequence r = ResampleSequence(s, 2.0);
  ASSERT_EQ(r.num_frames(), 3);
  const torch::Tensor mid = AxisAngleToMatrix(r.root_orient[1]);
  const torch::Tensor half_turn = torch::diag(torch::tensor({-1.0, -1.0, 1.0}, kF64));
  EXPECT_LT(MaxAbsDiff(mid, half_turn), 1e-12);
  EXPECT_LT(MaxAbsDiff(r.trans[1], (s.trans[0] + s.trans[1]) / 2), 1e-15);
}

TEST(ResampleTest, RejectsBadRates) {
  const MotionSequence s = RandomSequence(4, 30.0, 0, 16);
  EXPECT_EQ(ErrorOf([&] { ResampleSequence(s, 0.0); }), "target_fps: must be positive, got 0");
  EXPECT_EQ(ErrorOf([&] { ResampleSequence(s, -5.0); }), "target_fps: must be positive, got -5");
  MotionSequence bad = s;
  bad.fps = -1.0;
  EXPECT_EQ(ErrorOf([&] { ResampleSequence(bad, 30.0); }),
            "sequence: frame rate must be positive, got -1");
}

}  // namespace
}  // namespace mdvae
