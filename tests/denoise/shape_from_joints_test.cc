#include "denoise/shape_from_joints.h"

#include <gtest/gtest.h>

#include "denoise/denoise_test_util.h"
#include "test_support.h"

namespace mdvae {
namespace {

using namespace denoise_test;

// Rest-pose lengths (cm) of the 21 bones among joints 0..21 for the given betas.
torch::Tensor RestBoneLengthsCm(const BodyModel& body, const torch::Tensor& betas) {
  const auto rest = body.RestJoints(betas.to(body.dtype()).unsqueeze(0))[0].to(torch::kFloat64) * 100.0;
  std::vector<torch::Tensor> out;
  for (int64_t j = 1; j < 22; ++j) out.push_back((rest[j] - rest[body.parents()[j]]).norm());
  return torch::stack(out);
}

// A performer of another shape walking: joints [N,22,3] metres.
torch::Tensor PerformerJoints(const BodyModel& body, const torch::Tensor& betas, int64_t n) {
  MotionSequence seq = SyntheticMotion(n);
  seq.betas = betas;
  return SequenceJoints(seq, body).to(torch::kFloat64);
}

TEST(ShapeFromJoints, CleanJointsGiveThePerformersBoneLengths) {
  const BodyModel body = TinyBody();
  torch::manual_seed(7);
  const auto truth = torch::randn({body.num_betas()}, torch::kFloat64) * 1.5;
  const auto joints = PerformerJoints(body, truth, 60);
  const auto mask = torch::ones({60, 22}, torch::kBool);
  const auto betas = FitBetasToBoneLengths(body, joints, mask);
  ASSERT_EQ(betas.size(0), body.num_betas());
  const auto err = (RestBoneLengthsCm(body, betas) - RestBoneLengthsCm(body, truth)).abs();
  const auto mean_shape_err = (RestBoneLengthsCm(body, torch::zeros_like(truth)) - RestBoneLengthsCm(body, truth)).abs();
  EXPECT_GT(mean_shape_err.max().item<double>(), 1.0);  // the case matters: > 1 cm off
  EXPECT_LT(err.max().item<double>(), 0.3);             // the fit: within 3 mm on every bone
}

TEST(ShapeFromJoints, NoisyJointsAreDebiased) {
  // 4 cm per-coordinate noise lengthens a 12 cm bone's measured length by ~30 %; the
  // second-difference estimate of the noise removes most of that bias.
  const BodyModel body = TinyBody();
  torch::manual_seed(8);
  const auto truth = torch::randn({body.num_betas()}, torch::kFloat64);
  const int64_t n = 300;
  const auto clean = PerformerJoints(body, truth, n);
  const auto noisy = clean + torch::randn_like(clean) * 0.04;
  const auto mask = torch::ones({n, 22}, torch::kBool);
  const auto want = RestBoneLengthsCm(body, truth);
  ShapeFromJointsOptions raw;
  raw.debias_noise = false;
  const double err_raw = (RestBoneLengthsCm(body, FitBetasToBoneLengths(body, noisy, mask, raw)) - want).abs().mean().item<double>();
  const double err = (RestBoneLengthsCm(body, FitBetasToBoneLengths(body, noisy, mask)) - want).abs().mean().item<double>();
  EXPECT_LT(err, 0.5 * err_raw);
  EXPECT_LT(err, 1.0);  // cm, mean over bones
}

TEST(ShapeFromJoints, UnobservedJointsHaveNoTermAndBadShapesAreErrors) {
  const BodyModel body = TinyBody();
  torch::manual_seed(9);
  const auto truth = torch::randn({body.num_betas()}, torch::kFloat64);
  auto joints = PerformerJoints(body, truth, 40);
  auto mask = torch::ones({40, 22}, torch::kBool);
  const auto reference = FitBetasToBoneLengths(body, joints, mask);
  // A wild value under a 0 mask reaches no term: the other 20 bones keep their lengths (the
  // head's bone, now unobserved, follows the shape prior).
  joints.select(1, 15).fill_(1e3);
  mask.select(1, 15).fill_(false);
  const auto masked = FitBetasToBoneLengths(body, joints, mask);
  auto diff = (RestBoneLengthsCm(body, masked) - RestBoneLengthsCm(body, reference)).abs();
  diff[15 - 1] = 0.0;
  EXPECT_TRUE(torch::isfinite(masked).all().item<bool>());
  EXPECT_LT(diff.max().item<double>(), 0.3);
  EXPECT_EQ(testing::ErrorOf([&] { FitBetasToBoneLengths(body, joints.narrow(1, 0, 21), mask); }),
            "shape from joints: joints must be [N,22,3] with a [N,22] mask, got [40, 21, 3]");
}

}  // namespace
}  // namespace mdvae
