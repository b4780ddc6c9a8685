// finetune-clip (a tuned COPY, the loaded model untouched) and the optimisation mode end to end
// through Denoise, on a prepared observation at another frame rate.
#include <gtest/gtest.h>

#include <cmath>

#include "denoise/denoise_test_util.h"
#include "denoise/internal/clip_finetune.h"
#include "denoise/denoise.h"

namespace mdvae {
namespace {

using denoise_test::NoisyJointObservation;
using denoise_test::SyntheticMotion;
using denoise_test::TinyBody;
using denoise_test::TinyDenoiser;

std::vector<torch::Tensor> Snapshot(const MotionDenoiser& m) {
  std::vector<torch::Tensor> out;
  for (const auto& p : m->parameters()) out.push_back(p.detach().clone());
  for (const auto& b : m->buffers()) out.push_back(b.detach().clone());
  return out;
}

bool Same(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!torch::equal(a[i], b[i])) return false;
  }
  return true;
}

TEST(ClipFinetuneTest, CloneIsAnIndependentExactCopy) {
  MotionDenoiser model = TinyDenoiser(3);
  MotionDenoiser copy = CloneDenoiser(model);
  EXPECT_TRUE(Same(Snapshot(model), Snapshot(copy)));
  const auto before = Snapshot(model);
  {
    torch::NoGradGuard g;
    copy->TrainableParameters().front().add_(1.0);
  }
  EXPECT_TRUE(Same(before, Snapshot(model)));
  EXPECT_FALSE(Same(before, Snapshot(copy)));
  // The frozen decoder stays frozen in the copy.
  for (const auto& p : copy->dvae()->decoder()->parameters()) EXPECT_FALSE(p.requires_grad());
}

// finetune-clip through Denoise on a 24-frame noisy clip, stride 3.
DenoiseResult FinetuneClip(MotionDenoiser& model, int iterations, DenoiseSummary* summary) {
  const Observation obs = NoisyJointObservation(SyntheticMotion(24), TinyBody(), 0.02);
  DenoiseOptions options;
  options.mode = DenoiseMode::kFinetuneClip;
  options.finetune_clip.iterations = iterations;
  options.stride = 3;
  return Denoise(model, TinyBody(), obs, "clip", options, summary);
}

TEST(ClipFinetuneTest, TunesACopyAndLowersItsLoss) {
  MotionDenoiser model = TinyDenoiser(4);
  const auto before = Snapshot(model);
  DenoiseSummary summary;
  const DenoiseResult r = FinetuneClip(model, 30, &summary);
  EXPECT_EQ(summary.mode, DenoiseMode::kFinetuneClip);
  const ClipFinetuneSummary& s = summary.finetune_clip;
  EXPECT_TRUE(Same(before, Snapshot(model)));  // the loaded model is untouched
  EXPECT_EQ(s.iterations, 30);
  EXPECT_GT(s.windows, 1);
  EXPECT_LT(s.final_loss, s.initial_loss);
  EXPECT_EQ(r.joints.sizes(), (std::vector<int64_t>{24, 22, 3}));
  EXPECT_TRUE(torch::isfinite(r.joints).all().item<bool>());
  EXPECT_NE(summary.ToJson().find("\"mode\": \"finetune-clip\""), std::string::npos);
  EXPECT_EQ(summary.OneLine(), s.OneLine());
}

TEST(ClipFinetuneTest, TunesADenoiserWithAResidualPrior) {
  // The chain that steps the frozen decoder (posterior_state "residual") through the clip's
  // fine-tuning and the regression pass that follows it.
  MotionDenoiser model = TinyDenoiser(6, "residual");
  const auto before = Snapshot(model);
  DenoiseSummary summary;
  const DenoiseResult r = FinetuneClip(model, 5, &summary);
  EXPECT_TRUE(Same(before, Snapshot(model)));
  EXPECT_EQ(summary.finetune_clip.iterations, 5);
  EXPECT_TRUE(std::isfinite(summary.finetune_clip.final_loss));
  EXPECT_EQ(r.joints.sizes(), (std::vector<int64_t>{24, 22, 3}));
  EXPECT_TRUE(torch::isfinite(r.joints).all().item<bool>());
}

TEST(OptimizeDenoiseTest, ResultAtTheInputRateWithItsMask) {
  MotionDenoiser model = TinyDenoiser(5);
  Observation obs = NoisyJointObservation(SyntheticMotion(37, 60.0), TinyBody(), 0.01);  // 60 Hz
  obs.mask[10][4] = false;
  DenoiseOptions options;
  options.mode = DenoiseMode::kOptimize;
  options.latent_fit.solver.max_num_iterations = 15;
  options.latent_fit.log = false;
  options.stride = 3;
  DenoiseSummary summary;
  const DenoiseResult r = Denoise(model, TinyBody(), obs, "clip", options, &summary);
  const LatentFitSummary& s = summary.latent_fit;
  EXPECT_EQ(r.fps, 60.0);
  EXPECT_EQ(r.joints.sizes(), (std::vector<int64_t>{37, 22, 3}));
  EXPECT_EQ(r.motion.pose_body.size(0), 37);
  EXPECT_FALSE(r.mask[10][4].item<bool>());
  EXPECT_TRUE(torch::isfinite(r.joints).all().item<bool>());
  EXPECT_TRUE(torch::isfinite(r.noise_variance).all().item<bool>());
  EXPECT_LT(s.final_cost, s.initial_cost);
  EXPECT_GT(s.windows, 1);
  EXPECT_EQ(s.warm_start, LatentWarmStart::kRegression);
  EXPECT_GT(s.iterations(), 0);
  EXPECT_LE(s.iterations(), 15);
  // Ceres's own summary is inside, and the JSON the CLI writes reads from it.
  EXPECT_EQ(s.solver.line_search_direction_type, ceres::LBFGS);
  EXPECT_NE(summary.ToJson().find("\"iterations\": " + std::to_string(s.iterations())), std::string::npos);
  EXPECT_NE(summary.ToJson().find("\"line_search\": \"lbfgs\""), std::string::npos);
  EXPECT_NEAR(s.final_cost, s.final_terms.total(), 1e-6 * std::abs(s.final_cost));
}

}  // namespace
}  // namespace mdvae
