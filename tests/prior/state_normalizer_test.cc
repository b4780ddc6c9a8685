#include "prior/state_normalizer.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "io_torch/npy_tensor.h"
#include "prior/checkpoint.h"
#include "prior/motion_dvae.h"
#include "prior/prior_test_util.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

TEST(StateNormalizer, StatisticsMatchAHandComputationAndFloorTheStd) {
  // Two windows of two frames, D = 2: dimension 0 takes 1, 3, 5, 7; dimension 1 is constant 4.
  const auto w = torch::tensor({1.f, 4.f, 3.f, 4.f, 5.f, 4.f, 7.f, 4.f}).reshape({2, 2, 2});
  const StateStatistics s = ComputeStateStatistics(w, /*min_std=*/0.5);
  EXPECT_FLOAT_EQ(s.mean[0].item<float>(), 4.f);
  EXPECT_FLOAT_EQ(s.mean[1].item<float>(), 4.f);
  EXPECT_FLOAT_EQ(s.std[0].item<float>(), std::sqrt(5.f));  // (9+1+1+9)/4
  EXPECT_FLOAT_EQ(s.std[1].item<float>(), 0.5f);           // 0 floored
  // Steps within windows only (1->3 and 5->7, never 3->5 across windows): 2 and 2; 0 and 0.
  EXPECT_FLOAT_EQ(s.step_mean[0].item<float>(), 2.f);
  EXPECT_FLOAT_EQ(s.step_mean[1].item<float>(), 0.f);
  EXPECT_FLOAT_EQ(s.step_std[0].item<float>(), 0.05f);  // 0 floored at the default min_step_std
  const auto uneven = torch::tensor({0.f, 1.f, 4.f}).reshape({1, 3, 1});  // steps 1 and 3
  const StateStatistics u = ComputeStateStatistics(uneven, 0.5, 0.01);
  EXPECT_FLOAT_EQ(u.step_mean[0].item<float>(), 2.f);
  EXPECT_FLOAT_EQ(u.step_std[0].item<float>(), 1.f);
}

TEST(StateNormalizer, RoundTripAndBadStatisticsRefused) {
  StateNormalizer n(3);
  n->Set(torch::tensor({1.f, -2.f, 3.f}), torch::tensor({2.f, 0.5f, 10.f}));
  const auto x = torch::tensor({{3.f, -1.f, 23.f}});
  EXPECT_TRUE(torch::allclose(n->Normalize(x), torch::tensor({{1.f, 2.f, 2.f}})));
  EXPECT_TRUE(torch::allclose(n->Denormalize(n->Normalize(x)), x));
  EXPECT_NE(ErrorOf([&] { n->Set(torch::zeros({2}), torch::ones({2})); }).find("3 entries"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { n->Set(torch::zeros({3}), torch::tensor({1.f, 0.f, 1.f})); }).find("std > 0"),
            std::string::npos);
}

TEST(StateNormalizer, DecoderMeanIsDenormalisedAndEncoderReadsNormalisedStates) {
  torch::manual_seed(0);
  const DvaeConfig c = prior_test::TinyConfig();
  MotionDvae model(c);
  const auto window = torch::randn({2, c.window + 1, c.state_dim});
  model->eval();
  const auto before = model->Forward(window, /*sample=*/false);
  StateStatistics s{torch::linspace(-3, 3, c.state_dim), torch::linspace(0.5, 4, c.state_dim), {}, {}};
  model->SetStateStatistics(s);
  // Feeding the affinely mapped window through the normalised model gives the same latents
  // and the affinely mapped decoder means: the networks see exactly what they saw before.
  const auto mapped = window * s.std + s.mean;
  const auto after = model->Forward(mapped, /*sample=*/false);
  EXPECT_TRUE(torch::allclose(after.mu_q, before.mu_q, 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(after.mu_x, before.mu_x * s.std + s.mean, 1e-5, 1e-5));
}

TEST(StateNormalizer, StatisticsTravelInTheCheckpoint) {
  const DvaeConfig c = prior_test::TinyConfig();
  MotionDvae a(c), b(c);
  a->SetStateStatistics({torch::full({c.state_dim}, 2.f), torch::full({c.state_dim}, 3.f), {}, {}});
  const std::string path = testing::TempDir() + "/normalizer_checkpoint.npz";
  SaveCheckpoint(path, a, nullptr, nullptr, TrainingProgress{});
  EXPECT_TRUE(ReadNpz(path).Has("model/decoder.normalizer.std"));
  LoadCheckpoint(path, b, nullptr, nullptr, nullptr);
  EXPECT_TRUE(torch::equal(b->encoder()->normalizer()->mean(), torch::full({c.state_dim}, 2.f)));
  EXPECT_TRUE(torch::equal(b->decoder()->normalizer()->std(), torch::full({c.state_dim}, 3.f)));
}

}  // namespace
}  // namespace mdvae
