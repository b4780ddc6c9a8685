// Metrics against hand computations.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "test_support.h"
#include "eval/acceleration.h"
#include "eval/foot_skating.h"
#include "eval/position_error.h"
#include "eval/procrustes.h"
#include "eval_test_helpers.h"
#include "geometry/rotations.h"

namespace mdvae {
namespace {

const double kNaN = std::nan("");

torch::Tensor RandomJoints(int64_t n, uint64_t seed) {
  torch::manual_seed(seed);
  return torch::randn({n, 22, 3}, kF64) * 0.5;
}

TEST(Mpjpe, TranslationGivesItsLengthAndProcrustesRemovesIt) {
  const torch::Tensor gt = RandomJoints(7, 1);
  const torch::Tensor pred = gt + torch::tensor({0.01, 0.02, 0.02}, kF64);  // |t| = 3 cm
  EXPECT_NEAR(MpjpeMm(pred, gt), 30.0, 1e-9);
  EXPECT_NEAR(PaMpjpeMm(pred, gt), 0.0, 1e-7);
}

TEST(PaMpjpe, SimilarityTransformIsRemovedExactly) {
  const torch::Tensor gt = RandomJoints(5, 2);
  const torch::Tensor R = AxisAngleToMatrix(torch::tensor({{0.3, -1.1, 0.7}}, kF64))[0];
  const torch::Tensor pred = 1.3 * torch::matmul(gt, R.t()) + torch::tensor({1.0, -2.0, 0.5}, kF64);
  EXPECT_GT(MpjpeMm(pred, gt), 100.0);
  EXPECT_NEAR(PaMpjpeMm(pred, gt), 0.0, 1e-7);
}

TEST(Umeyama, RecoversScaleRotationTranslationAndNeverReflects) {
  const torch::Tensor x = RandomJoints(3, 3);
  const torch::Tensor R = AxisAngleToMatrix(torch::tensor({{0.0, 0.0, 0.5}, {1.0, 0.2, 0.0}, {0.1, 0.1, 2.0}}, kF64));
  const torch::Tensor y = 0.7 * torch::matmul(x, R.transpose(1, 2)) + torch::tensor({0.3, 0.2, 0.1}, kF64);
  const SimilarityTransform s = UmeyamaAlign(x, y, torch::ones({3, 22}, kF64));
  EXPECT_TRUE(s.valid.all().item<bool>());
  EXPECT_TRUE(torch::allclose(s.scale, torch::full({3}, 0.7, kF64), 1e-9, 1e-9));
  EXPECT_TRUE(torch::allclose(s.rotation, R, 1e-9, 1e-9));
  EXPECT_TRUE(torch::allclose(ApplySimilarity(s, x), y, 1e-9, 1e-9));
  // A mirror image cannot be matched by a rotation: det stays +1.
  const torch::Tensor mirrored = x * torch::tensor({-1.0, 1.0, 1.0}, kF64);
  const SimilarityTransform m = UmeyamaAlign(x, mirrored, torch::ones({3, 22}, kF64));
  EXPECT_TRUE(torch::allclose(torch::det(m.rotation), torch::ones({3}, kF64), 1e-9, 1e-9));
}

TEST(Umeyama, FramesWithFewerThanThreePointsAreInvalid) {
  const torch::Tensor x = RandomJoints(2, 4);
  torch::Tensor w = torch::ones({2, 22}, kF64);
  w[1].zero_();
  w[1][0] = 1, w[1][1] = 1;
  const SimilarityTransform s = UmeyamaAlign(x, x, w);
  EXPECT_TRUE(s.valid[0].item<bool>());
  EXPECT_FALSE(s.valid[1].item<bool>());
}

TEST(Mpjpe, MaskedGroundTruthAndMissingPredictionsAreExcluded) {
  torch::Tensor gt = RandomJoints(2, 6);
  torch::Tensor pred = gt.clone();
  pred.select(2, 0).add_(0.01);  // 1 cm everywhere
  pred[0][3][0] += 1.0;           // 1 m, but the GT is masked there
  gt[0][3][1] = kNaN;
  pred[1][5][0] += 2.0;           // 2 m, but the prediction is missing there
  pred[1][5][2] = kNaN;
  EXPECT_NEAR(MpjpeMm(pred, gt), 10.0, 1e-9);
  EXPECT_NEAR(PaMpjpeMm(pred, gt), 0.0, 1e-7);
  EXPECT_TRUE(std::isnan(MpjpeMm(torch::full({1, 22, 3}, kNaN, kF64), torch::zeros({1, 22, 3}, kF64))));
}

TEST(Mpjpe, UsesOnlyTheTwentyTwoBodyJoints) {
  torch::Tensor gt = torch::zeros({1, 24, 3}, kF64);
  torch::Tensor pred = gt.clone();
  pred[0][23][0] = 5.0;  // a hand joint
  EXPECT_DOUBLE_EQ(MpjpeMm(pred, gt), 0.0);
}

TEST(V2v, MeanVertexDistanceInMillimetres) {
  torch::Tensor gt = torch::zeros({2, 4, 3}, kF64);
  torch::Tensor pred = gt.clone();
  pred[0][0][2] = 0.004;  // one vertex of eight off by 4 mm
  EXPECT_NEAR(V2vMm(pred, gt), 0.5, 1e-12);
}

TEST(PointShapes, MismatchIsOneClearError) {
  EXPECT_EQ(testing::ErrorOf([] { MeanPointError(torch::zeros({3, 22, 3}), torch::zeros({4, 22, 3})); }),
            "point error: frame counts differ: 3 vs 4");
}

TEST(PointShapes, FewerThanTwentyTwoJointsIsOneClearError) {
  const torch::Tensor j21 = torch::zeros({3, 21, 3}, kF64), j24 = torch::zeros({3, 24, 3}, kF64);
  EXPECT_EQ(testing::ErrorOf([&] { MpjpeMm(j21, j21); }), "MPJPE: expected joints [N,J>=22,3], got [3, 21, 3]");
  EXPECT_EQ(testing::ErrorOf([&] { PaMpjpeMm(j24, j21); }), "PA-MPJPE: expected joints [N,J>=22,3], got [3, 21, 3]");
  EXPECT_EQ(testing::ErrorOf([&] { AccelerationErrorVsGt(j21, j24, 30.0); }),
            "acceleration error: expected joints [N,J>=22,3], got [3, 21, 3]");
  EXPECT_EQ(testing::ErrorOf([&] { MeanAccelerationMagnitude(torch::zeros({3, 22}, kF64), 30.0); }),
            "acceleration: expected joints [N,J>=22,3], got [3, 22]");
  EXPECT_EQ(testing::ErrorOf([&] { FootContacts(j21, 30.0, FootContactOptions()); }),
            "foot skating: expected joints [N,J>=22,3], got [3, 21, 3]");
  EXPECT_EQ(MpjpeMm(j24, j24), 0.0);
}

// p(t) = p0 + v t + a t^2 / 2, t = k / fps.
torch::Tensor ConstantAcceleration(int64_t n, double fps, const torch::Tensor& a) {
  const torch::Tensor t = (torch::arange(n, kF64) / fps).view({n, 1, 1});
  const torch::Tensor p0 = RandomJoints(1, 5), v = torch::tensor({0.5, -0.2, 0.1}, kF64);
  return p0 + v * t + 0.5 * a * t * t;
}

TEST(Acceleration, ConstantAccelerationIsExact) {
  const double fps = 30.0;
  const torch::Tensor a_gt = torch::tensor({0.0, 0.0, -9.81}, kF64);
  const torch::Tensor a_pred = torch::tensor({3.0, 0.0, -5.81}, kF64);  // |a_pred - a_gt| = 5
  const torch::Tensor gt = ConstantAcceleration(10, fps, a_gt);
  const torch::Tensor pred = ConstantAcceleration(10, fps, a_pred);
  EXPECT_NEAR(MeanAccelerationMagnitude(gt, fps), 9.81, 1e-8);
  EXPECT_NEAR(MeanAccelerationMagnitude(pred, fps), std::sqrt(9.0 + 5.81 * 5.81), 1e-8);
  const AccelerationError e = AccelerationErrorVsGt(pred, gt, fps);
  EXPECT_NEAR(e.m_per_s2, 5.0, 1e-8);
  EXPECT_NEAR(e.mm_per_frame2, 5.0 / (fps * fps) * 1000.0, 1e-8);
  // The same motion sampled at 60 Hz gives the same m/s^2.
  EXPECT_NEAR(MeanAccelerationMagnitude(ConstantAcceleration(10, 60.0, a_gt), 60.0), 9.81, 1e-8);
}

TEST(Acceleration, AFrameMissingRemovesTheThreeSecondDifferencesThatUseIt) {
  const torch::Tensor a = torch::tensor({0.0, 1.0, 0.0}, kF64);
  torch::Tensor p = ConstantAcceleration(6, 30.0, a);
  p[5][0][0] = 100.0;  // a wild last frame of joint 0
  p[5][0][1] = kNaN;   // ... masked
  EXPECT_NEAR(MeanAccelerationMagnitude(p, 30.0), 1.0, 1e-8);
  EXPECT_EQ(SecondDifference(p).size(0), 4);
  EXPECT_EQ(SecondDifference(p.narrow(0, 0, 2)).size(0), 0);
}

// Feet on the floor (z = 0.02) sliding along x at `speed` m/s; the rest of the body higher.
torch::Tensor SlidingFeet(int64_t n, double fps, double speed) {
  torch::Tensor j = torch::zeros({n, 22, 3}, kF64);
  j.select(2, 2).fill_(1.0);
  const torch::Tensor x = torch::arange(n, kF64) * speed / fps;
  for (int64_t foot : kFootJoints) {
    j.select(1, foot).select(1, 0).copy_(x);
    j.select(1, foot).select(1, 2).fill_(0.02);
  }
  return j;
}

TEST(FootSkating, FootSlidingOnTheGroundGivesItsSpeed) {
  const torch::Tensor j = SlidingFeet(31, 30.0, 0.4);
  const FootSkating s = MeasureFootSkating(j, j, 30.0, {});
  EXPECT_NEAR(s.mean_speed_m_s, 0.4, 1e-9);
  EXPECT_EQ(s.contact_steps, 30 * 4);
}

TEST(FootSkating, RaisedOrVerticallyMovingFeetAreNotInContact) {
  torch::Tensor j = SlidingFeet(11, 30.0, 0.4);
  // Left ankle lifted 10 cm on frames 5..10: steps 4..9 of that joint leave contact.
  j.select(1, 7).narrow(0, 5, 6).select(1, 2).fill_(0.12);
  // Right foot stays low (within 5 cm) but rises 3 cm in one frame: 0.9 m/s vertical.
  j[6][11][2] = 0.05;
  const torch::Tensor c = FootContacts(j, 30.0, {});
  ASSERT_EQ(c.size(0), 10);
  ASSERT_EQ(c.size(1), 4);
  EXPECT_EQ(c.select(1, 0).sum().item<int64_t>(), 4);   // steps 0..3
  EXPECT_EQ(c.select(1, 3).sum().item<int64_t>(), 8);   // steps 5 and 6 are excluded
  EXPECT_EQ(c.select(1, 1).sum().item<int64_t>(), 10);
  // A still prediction scored on the sliding ground truth's contacts skates at 0.
  torch::Tensor still = j.clone();
  still.select(2, 0).zero_();
  EXPECT_NEAR(MeasureFootSkating(still, j, 30.0, {}).mean_speed_m_s, 0.0, 1e-12);
}

TEST(FootSkating, FloorIsEachJointsLowestHeight) {
  torch::Tensor j = SlidingFeet(5, 30.0, 1.0);
  j.select(1, 7).select(1, 2).fill_(0.09);  // the ankle rests 7 cm above the toes
  EXPECT_EQ(FootContacts(j, 30.0, {}).select(1, 0).sum().item<int64_t>(), 4);
}

}  // namespace
}  // namespace mdvae
