// DenoiseOptions: the names the command parses, the defaults each mode starts from, the checks
// Denoise runs before any work, and the inference settings: the model's own unless the call
// gives its own, and the model unchanged either way.
#include "denoise/denoise_options.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "denoise/denoise.h"
#include "denoise/denoise_test_util.h"
#include "config/inference_options.h"
#include "test_support.h"

namespace mdvae {
namespace {

using namespace denoise_test;
using testing::ErrorOf;

TEST(DenoiseOptions, NamesRoundTripAndUnknownNamesAreRefused) {
  for (const DenoiseMode m : {DenoiseMode::kRegression, DenoiseMode::kOptimize, DenoiseMode::kFinetuneClip}) {
    EXPECT_EQ(ParseDenoiseMode(DenoiseModeName(m), "x"), m);
  }
  EXPECT_EQ(ErrorOf([] { ParseDenoiseMode("bogus", "--mode"); }),
            "--mode: unknown mode 'bogus' (available: regression, optimize, finetune-clip)");
  for (const auto d : {ceres::LBFGS, ceres::BFGS, ceres::STEEPEST_DESCENT}) {
    EXPECT_EQ(ParseLineSearchDirection(LineSearchDirectionName(d), "x"), d);
  }
  EXPECT_EQ(ParseLineSearchDirection("steepest", "x"), ceres::STEEPEST_DESCENT);
  EXPECT_EQ(ErrorOf([] { ParseLineSearchDirection("newton", "--opt_line_search"); }),
            "--opt_line_search: unknown line search direction 'newton' (lbfgs, bfgs or steepest)");
  EXPECT_EQ(ParseLatentWarmStart("prior", "x"), LatentWarmStart::kPrior);
  EXPECT_EQ(ParseLatentWarmStart(LatentWarmStartName(LatentWarmStart::kRegression), "x"), LatentWarmStart::kRegression);
  EXPECT_EQ(ErrorOf([] { ParseLatentWarmStart("zero", "--opt_warm_start"); }),
            "--opt_warm_start: unknown warm start 'zero' (regression or prior)");
}

TEST(DenoiseOptions, TheSolverStartsFromTheProjectsDefaults) {
  const LatentFitOptions o;
  EXPECT_EQ(o.solver.line_search_direction_type, ceres::LBFGS);
  EXPECT_EQ(o.solver.max_num_iterations, 100);
  EXPECT_EQ(o.solver.max_lbfgs_rank, 20);
  EXPECT_DOUBLE_EQ(o.solver.function_tolerance, 1e-7);
  EXPECT_TRUE(o.solver.use_approximate_eigenvalue_bfgs_scaling);
  EXPECT_EQ(o.solver.logging_type, ceres::SILENT);
  EXPECT_EQ(o.warm_start, LatentWarmStart::kRegression);
  EXPECT_EQ(ClipFinetuneOptions().iterations, 50);
}

TEST(DenoiseOptions, BadSettingsGiveOneLineErrors) {
  DenoiseOptions o;
  o.stride = 0;
  EXPECT_EQ(ErrorOf([&] { o.Validate("opts"); }), "opts: window stride must be >= 1, got 0");
  o = DenoiseOptions();
  o.network_threads = 0;
  EXPECT_EQ(ErrorOf([&] { o.Validate("opts"); }), "opts: network threads must be >= 1, got 0");
  // A mode's own settings are checked when that mode runs: Ceres's own check and message.
  o = DenoiseOptions();
  o.latent_fit.solver.max_lbfgs_rank = 0;
  o.Validate("opts");
  o.mode = DenoiseMode::kOptimize;
  const std::string lbfgs = ErrorOf([&] { o.Validate("opts"); });
  EXPECT_EQ(lbfgs.rfind("opts: ", 0), 0u) << lbfgs;
  EXPECT_NE(lbfgs.find("max_lbfgs_rank"), std::string::npos) << lbfgs;
  o = DenoiseOptions();
  o.mode = DenoiseMode::kFinetuneClip;
  o.finetune_clip.iterations = -2;
  EXPECT_EQ(ErrorOf([&] { o.Validate("opts"); }), "opts: iterations must be >= 0, got -2");
  o.finetune_clip = ClipFinetuneOptions();
  o.finetune_clip.learning_rate = 0;
  EXPECT_EQ(ErrorOf([&] { o.Validate("opts"); }), "opts: learning rate must be > 0, got 0");
}

TEST(InferenceOptions, TheConfigsSettingsRoundTripAndBadValuesAreRefused) {
  DenoiserConfig c = TinyDenoiserConfig();
  c.decoder_variance_cm2 = 9.0;
  c.canonical_sigma_frames = 2.0;
  c.fusion_observation_sigma_frames = 1.5;
  c.fusion_decoder_sigma_frames = 0.5;
  c.fusion_decoder_sharp_speed_m_s = 1.5;
  c.fusion_decoder_sharp_sigma_frames = 0.75;
  const InferenceOptions o = InferenceOptionsOf(c);
  EXPECT_DOUBLE_EQ(o.decoder_variance_cm2, 9.0);
  EXPECT_DOUBLE_EQ(o.canonical_sigma_frames, 2.0);
  EXPECT_DOUBLE_EQ(o.fusion_observation_sigma_frames, 1.5);
  EXPECT_DOUBLE_EQ(o.fusion_decoder_sigma_frames, 0.5);
  EXPECT_DOUBLE_EQ(o.fusion_decoder_sharp_speed_m_s, 1.5);
  EXPECT_DOUBLE_EQ(o.fusion_decoder_sharp_sigma_frames, 0.75);
  DenoiserConfig back = TinyDenoiserConfig();
  SetInferenceOptions(o, &back);
  EXPECT_EQ(DenoiserConfigToJson(back), DenoiserConfigToJson(c));
  // Metres for the fusion, which works on DenoiseResult's joints.
  EXPECT_DOUBLE_EQ(FusionOptionsOf(o).decoder_variance, 9.0 / 1e4);
  EXPECT_DOUBLE_EQ(FusionOptionsOf(o).decoder_sharp_speed, 1.5 / 30.0);  // metres per frame at 30 Hz
  EXPECT_DOUBLE_EQ(FusionOptionsOf(o).decoder_sharp_sigma_frames, 0.75);  // frames, as given
  EXPECT_EQ(DenoiserConfigFromJson(DenoiserConfigToJson(c), "j").fusion_decoder_sharp_speed_m_s, 1.5);
  EXPECT_EQ(DenoiserConfigFromJson(DenoiserConfigToJson(c), "j").fusion_decoder_sharp_sigma_frames, 0.75);
  InferenceOptions bad = o;
  bad.decoder_variance_cm2 = -1;
  EXPECT_EQ(ErrorOf([&] { bad.Validate("--decoder_variance_cm2"); }),
            "--decoder_variance_cm2: decoder_variance_cm2 must be > 0, got -1");
  bad = o;
  bad.canonical_sigma_frames = -1;
  EXPECT_EQ(ErrorOf([&] { bad.Validate("x"); }), "x: canonical_sigma_frames must be >= 0, got -1");
  bad = o;
  bad.fusion_decoder_sigma_frames = -3;
  EXPECT_EQ(ErrorOf([&] { bad.Validate("x"); }), "x: fusion kernel widths must be >= 0, got -3");
  InferenceOverrides sharp;
  sharp.fusion_decoder_sharp_speed_m_s = -2;
  EXPECT_EQ(ErrorOf([&] { WithInferenceOverrides(o, sharp); }),
            "--fusion_decoder_sharp_speed_m_s: fusion_decoder_sharp_speed_m_s must be >= 0, got -2");
  sharp.fusion_decoder_sharp_speed_m_s = 0.0;
  sharp.fusion_decoder_sharp_sigma_frames = -0.5;
  EXPECT_EQ(ErrorOf([&] { WithInferenceOverrides(o, sharp); }),
            "--fusion_decoder_sharp_sigma_frames: fusion kernel widths must be >= 0, got -0.5");
  sharp.fusion_decoder_sharp_sigma_frames = 1.0;
  sharp.fusion_observation_sigma_frames = 4.0;
  const InferenceOptions overridden = WithInferenceOverrides(o, sharp);
  EXPECT_EQ(overridden.fusion_decoder_sharp_speed_m_s, 0.0);
  EXPECT_EQ(overridden.fusion_decoder_sharp_sigma_frames, 1.0);
  EXPECT_EQ(overridden.fusion_observation_sigma_frames, 4.0);
  EXPECT_EQ(overridden.fusion_decoder_sigma_frames, 0.5);  // -1: the model's
  EXPECT_EQ(overridden.decoder_variance_cm2, 9.0);         // 0: the model's
  DenoiseOptions options;
  options.inference = bad;
  EXPECT_EQ(ErrorOf([&] { options.Validate("denoise options"); }),
            "denoise options: fusion kernel widths must be >= 0, got -3");
}

TEST(InferenceOptions, UnsetMeansTheModelsOwnAndTheModelIsNotChanged) {
  const BodyModel body = TinyBody();
  DenoiserConfig c = TinyDenoiserConfig();
  c.decoder_variance_cm2 = 4.0;
  const MotionDenoiser model(MotionDvae(TinyDvaeConfig()), c);
  const Observation obs = NoisyJointObservation(SyntheticMotion(16), body, 0.02);
  DenoiseOptions options;
  options.stride = 3;
  const DenoiseResult own = Denoise(model, body, obs, "c.npz", options);
  options.inference = InferenceOptionsOf(c);
  EXPECT_TRUE(torch::equal(Denoise(model, body, obs, "c.npz", options).joints, own.joints));
  options.inference->decoder_variance_cm2 = 0.25;  // trusts the decoder more
  const DenoiseResult other = Denoise(model, body, obs, "c.npz", options);
  EXPECT_GT((other.joints - own.joints).abs().max().item<double>(), 1e-5);
  EXPECT_TRUE(torch::equal(other.decoded_joints, own.decoded_joints));
  EXPECT_DOUBLE_EQ(model->config().decoder_variance_cm2, 4.0);
  EXPECT_TRUE(model->is_training());  // a model built for fine-tuning, its mode left as it was
}

// The windows' canonical frames follow the model's canonical_sigma_frames unless the call's
// inference settings give their own (then the model's is not used).
TEST(InferenceOptions, CanonicalSmoothingIsTheModelsUnlessSet) {
  const BodyModel body = TinyBody();
  DenoiserConfig c = TinyDenoiserConfig();
  c.canonical_sigma_frames = 2.5;
  torch::manual_seed(3);
  const MotionDenoiser model(MotionDvae(TinyDvaeConfig()), c);
  const Observation obs = NoisyJointObservation(SyntheticMotion(20), body, 0.03);
  DenoiseOptions options;
  options.stride = 3;
  const torch::Tensor own = Denoise(model, body, obs, "c.npz", options).decoded_joints;
  const torch::Tensor smoothed =
      Denoise(model, body, ClipFromObservation(obs, body, "c.npz", {}, 2.5), options).decoded_joints;
  EXPECT_TRUE(torch::allclose(own, smoothed, 1e-6, 1e-9));
  InferenceOptions raw = InferenceOptionsOf(c);
  raw.canonical_sigma_frames = 0;
  options.inference = raw;
  const torch::Tensor unsmoothed = Denoise(model, body, obs, "c.npz", options).decoded_joints;
  EXPECT_GT((unsmoothed - own).abs().max().item<double>(), 1e-5);
}

}  // namespace
}  // namespace mdvae
