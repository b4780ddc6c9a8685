#include "denoise/internal/regression_network.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "denoise/denoise_test_util.h"
#include "test_support.h"

namespace mdvae {
namespace {

using namespace denoise_test;
using testing::ErrorOf;

// A tiny denoiser whose normalisers are not the identity (so that both are exercised).
MotionDenoiser TinyModel(const std::string& decoder_output, int seed, const std::string& posterior_state = "encoder") {
  DvaeConfig c = TinyDvaeConfig();
  c.decoder_output = decoder_output;
  c.posterior_state = posterior_state;
  torch::manual_seed(seed);
  MotionDvae dvae(c);
  // The step statistics are read by the "velocity" form only.
  dvae->SetStateStatistics({torch::randn({201}) * 5, torch::rand({201}) * 3 + 0.5, torch::randn({201}) * 0.3,
                            torch::rand({201}) + 0.2});
  MotionDenoiser model(dvae, TinyDenoiserConfig());
  model->eval();
  return model;
}

DenoiserBatch RandomBatch(int64_t B, int64_t L, int seed) {
  torch::manual_seed(seed);
  DenoiserBatch b{torch::randn({B, L, 201}) * 10, torch::randn({B, L, 66}) * 20,
                  (torch::rand({B, L, 66}) > 0.2).to(torch::kFloat32), torch::Tensor()};
  return b;
}

double MaxRelative(const torch::Tensor& a, const torch::Tensor& b) {
  EXPECT_EQ(a.sizes(), b.sizes());
  return ((a - b).abs() / (b.abs() + 1.0)).max().item<double>();
}

// Every field regression mode reads, against the LibTorch forward with sample = false; on one
// thread and with every layer split over a team of `threads`.
void ExpectSameAsLibTorch(MotionDenoiser& model, const DenoiserBatch& batch, int threads = 1) {
  torch::NoGradGuard no_grad;
  const DenoiserOutput ref = model->Forward(batch, false);
  const DenoiserOutput out = model->ForwardRegression(batch, threads);
  EXPECT_LT(MaxRelative(out.x0.mu, ref.x0.mu), 1e-5);
  EXPECT_LT(MaxRelative(out.x0.logvar, ref.x0.logvar), 1e-5);
  EXPECT_LT(MaxRelative(out.z, ref.z), 1e-5);
  EXPECT_LT(MaxRelative(out.logvar_q, ref.logvar_q), 1e-5);
  EXPECT_LT(MaxRelative(out.mu_x, ref.mu_x), 1e-5);
  EXPECT_LT(MaxRelative(out.h, ref.h), 1e-5);
  EXPECT_LT(MaxRelative(out.noise.alpha, ref.noise.alpha), 1e-5);
  EXPECT_LT(MaxRelative(out.noise.beta, ref.noise.beta), 1e-5);
  EXPECT_FALSE(out.mu_p.defined());
}

TEST(RegressionNetwork, MatchesTheLibTorchForwardForManyWindowsAndForOne) {
  for (const char* form : {"absolute", "offset", "velocity"}) {
    SCOPED_TRACE(form);
    MotionDenoiser model = TinyModel(form, 3);
    ExpectSameAsLibTorch(model, RandomBatch(3, 7, 4));  // sgemm path
    ExpectSameAsLibTorch(model, RandomBatch(1, 7, 5));  // sgemv path
    ExpectSameAsLibTorch(model, RandomBatch(2, 2, 6));  // T = 1: no latent LSTM step
  }
}

// The posterior chain on the decoder's recurrence, and reading s_t - mu_x(t-1) as well: every
// decoder form (the residual's mean and scale depend on it), on one thread and split over two.
TEST(RegressionNetwork, MatchesTheLibTorchForwardWithTheDecoderAndResidualChains) {
  for (const char* state : {"decoder", "residual"}) {
    for (const char* form : {"absolute", "offset", "velocity"}) {
      SCOPED_TRACE(std::string(state) + " " + form);
      MotionDenoiser model = TinyModel(form, 21, state);
      for (int threads : {1, 2}) {
        SCOPED_TRACE(threads);
        ExpectSameAsLibTorch(model, RandomBatch(3, 7, 22), threads);  // sgemm path
        ExpectSameAsLibTorch(model, RandomBatch(1, 7, 23), threads);  // sgemv path
        ExpectSameAsLibTorch(model, RandomBatch(2, 2, 24), threads);  // T = 1: one chain step
      }
    }
  }
}

TEST(RegressionNetwork, SplitOverAThreadTeamGivesTheSameResult) {
  MotionDenoiser model = TinyModel("absolute", 11);
  for (int threads : {2, 3}) {
    SCOPED_TRACE(threads);
    ExpectSameAsLibTorch(model, RandomBatch(1, 7, 12), threads);
    ExpectSameAsLibTorch(model, RandomBatch(3, 5, 13), threads);
  }
}

TEST(RegressionNetwork, IsRebuiltWhenAWeightChangesAndReusedOtherwise) {
  MotionDenoiser model = TinyModel("absolute", 7);
  const DenoiserBatch batch = RandomBatch(2, 5, 8);
  const auto first = model->regression_network();
  EXPECT_EQ(model->regression_network().get(), first.get());
  torch::Tensor before;
  {
    torch::NoGradGuard no_grad;
    before = model->ForwardRegression(batch).mu_x;
    // As an optimiser step or a checkpoint load would: an in-place write to one weight.
    model->named_parameters()["dvae.decoder.output.output.bias"].add_(1.0);
  }
  EXPECT_NE(model->regression_network().get(), first.get());
  ExpectSameAsLibTorch(model, batch);
  torch::NoGradGuard no_grad;
  EXPECT_GT((model->ForwardRegression(batch).mu_x - before).abs().max().item<double>(), 0.1);
}

TEST(RegressionNetwork, RefusesAWrongBatchShape) {
  MotionDenoiser model = TinyModel("absolute", 9);
  DenoiserBatch batch = RandomBatch(2, 5, 10);
  batch.y = torch::zeros({2, 5, 60});
  EXPECT_NE(ErrorOf([&] { model->ForwardRegression(batch); }).find("y and mask must be [2, 5, 66]"),
            std::string::npos);
  batch = RandomBatch(2, 1, 10);
  EXPECT_NE(ErrorOf([&] { model->ForwardRegression(batch); }).find("with T >= 1"), std::string::npos);
}

}  // namespace
}  // namespace mdvae
