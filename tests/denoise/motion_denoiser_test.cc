#include "denoise/motion_denoiser.h"

#include <gtest/gtest.h>

#include "common/error.h"

#include "denoise/denoise_test_util.h"
#include "denoise/internal/elbo_terms.h"
#include "denoise/observation_clip.h"
#include "test_support.h"

namespace mdvae {
namespace {

using namespace denoise_test;
using testing::ErrorOf;

TEST(MotionDenoiser, NoisePredictorStartsAtTheNoisePrior) {
  // lambda 8, s 2 cm: IG(4, 16); alpha and beta start within a few percent of them, so
  // E[v] = beta / (alpha - 1) starts near the prior mean 16 / 3 cm^2.
  DenoiserConfig c = TinyDenoiserConfig();
  c.noise_prior_lambda = 8.0;
  c.noise_prior_scale_cm = 2.0;
  torch::manual_seed(5);
  MotionDenoiser model(MotionDvae(TinyDvaeConfig()), c);
  const int64_t B = 2, L = 7;
  DenoiserBatch b{torch::randn({B, L, 201}), torch::randn({B, L, 66}) * 20, torch::ones({B, L, 66}),
                  torch::Tensor()};
  const DenoiserOutput out = model->Forward(b, false);
  EXPECT_NEAR(out.noise.alpha.mean().item<double>(), 4.0, 0.1);
  EXPECT_NEAR(out.noise.beta.mean().item<double>(), 16.0, 0.4);
  EXPECT_LT((out.noise.alpha - 4.0).abs().max().item<double>(), 0.3);
}

// Each inference setting of denoiser.json: round trip, the value of files written before the
// key existed, and the error for a bad value.
TEST(DenoiserConfig, InferenceSettingsRoundTripDefaultAndAreChecked) {
  struct Case {
    double DenoiserConfig::*field;
    double value, missing;
    const char* bad_json;
    const char* error;
  };
  const Case cases[] = {
      // The seed's sigma_x^2 = 1.
      {&DenoiserConfig::decoder_variance_cm2, 6.25, 1.0, "{\"decoder_variance_cm2\": 0}",
       "d.json: decoder_variance_cm2 must be > 0, got 0"},
      // denoiser.json files written before the key existed: the raw observation's frame.
      {&DenoiserConfig::canonical_sigma_frames, 4.5, 0.0, "{\"canonical_sigma_frames\": -1}",
       "d.json: canonical_sigma_frames must be >= 0, got -1"},
  };
  for (const Case& k : cases) {
    DenoiserConfig c;
    c.*k.field = k.value;
    EXPECT_DOUBLE_EQ(DenoiserConfigFromJson(DenoiserConfigToJson(c), "d.json").*k.field, k.value);
    EXPECT_DOUBLE_EQ(DenoiserConfigFromJson("{}", "d.json").*k.field, k.missing);
    EXPECT_EQ(ErrorOf([&] { DenoiserConfigFromJson(k.bad_json, "d.json"); }), k.error);
  }
}

TEST(MotionDenoiser, ShapesAndFrozenPrior) {
  MotionDenoiser model = TinyDenoiser();
  const int64_t B = 3, L = 7;
  DenoiserBatch b{torch::randn({B, L, 201}), torch::randn({B, L, 66}), torch::ones({B, L, 66}),
                  torch::Tensor()};
  const DenoiserOutput out = model->Forward(b, true);
  EXPECT_EQ(out.x0.mu.sizes(), (std::vector<int64_t>{B, 201}));
  EXPECT_EQ(out.mu_x.sizes(), (std::vector<int64_t>{B, L - 1, 201}));
  EXPECT_EQ(out.z.sizes(), (std::vector<int64_t>{B, L - 1, 4}));
  EXPECT_EQ(out.h.sizes(), (std::vector<int64_t>{B, L, 16}));
  EXPECT_EQ(out.noise.alpha.sizes(), (std::vector<int64_t>{B, L, 66}));
  EXPECT_TRUE((out.noise.alpha > 1.0).all().item<bool>());
  EXPECT_TRUE((out.noise.beta > 0.0).all().item<bool>());
  for (const auto& p : model->dvae()->decoder()->parameters()) EXPECT_FALSE(p.requires_grad());
  for (const auto& p : model->dvae()->prior()->parameters()) EXPECT_FALSE(p.requires_grad());
  model->train(true);
  EXPECT_FALSE(model->dvae()->decoder()->is_training());
  EXPECT_TRUE(model->dvae()->encoder()->is_training());
  // Encoder + predictors are what fine-tuning sees, all trainable.
  const auto trainable = model->TrainableParameters();
  EXPECT_EQ(trainable.size(), model->dvae()->encoder()->parameters().size() +
                                  model->parameters().size() - model->dvae()->parameters().size());
  EXPECT_THROW(model->Forward({torch::randn({B, L, 200}), b.y, b.mask, {}}, false), Error);
}

TEST(MotionDenoiser, DecoderAndResidualChainsReadTheDecodedMotion) {
  // posterior_state "decoder": q(z_t) = e_glob([h_{t-1}, h^data_t]) with the frozen decoder's
  // h_{t-1} of the z drawn (h_0 = d_ini(x0), x0 from q_omega); "residual" also reads
  // (s_t - mu_x(t-1)) / scale with mu_x(0) = x0. Checked against an independent Decode.
  for (const char* state : {"decoder", "residual"}) {
    SCOPED_TRACE(state);
    MotionDenoiser model = TinyDenoiser(8, state);
    model->dvae()->SetStateStatistics({torch::randn({201}), torch::rand({201}) + 0.5, {}, {}});
    const int64_t B = 2, L = 6;
    torch::manual_seed(9);
    DenoiserBatch b{torch::randn({B, L, 201}), torch::randn({B, L, 66}), torch::ones({B, L, 66}), torch::Tensor()};
    const bool residual = std::string(state) == "residual";
    {
      torch::NoGradGuard g;
      const DenoiserOutput out = model->Forward(b, false);
      auto dvae = model->dvae();
      const auto x0 = out.x0.mu;
      const DecoderOutput dec = dvae->Decode(x0, out.z);
      const auto h_prev = torch::cat({dvae->decoder()->Initial(x0).h.unsqueeze(1), dec.h.slice(1, 0, -1)}, 1);
      const auto mean_prev = torch::cat({x0.unsqueeze(1), dec.mu_x.slice(1, 0, -1)}, 1);
      const auto s = b.states.slice(1, 1);
      const auto terms = dvae->encoder()->PosteriorDataTerm(dvae->encoder()->DataStates(s));
      for (int64_t t = 0; t < L - 1; ++t) {
        const auto r = residual ? (s.select(1, t) - mean_prev.select(1, t)) / dvae->decoder()->StepScale()
                                : torch::Tensor();
        const GaussianParams q = dvae->encoder()->PosteriorStep(h_prev.select(1, t), terms.select(1, t), r);
        EXPECT_TRUE(torch::allclose(q.mu, out.mu_q.select(1, t), 1e-4, 1e-5)) << t;
      }
      EXPECT_TRUE(torch::allclose(out.h.slice(1, 0, 1), h_prev.slice(1, 0, 1)));
    }
    // Fine-tuning's gradient reaches e_glob and q_omega; the decoder it steps stays frozen.
    const DenoiserOutput out = model->Forward(b, true);
    DenoiserLoss(out, b, TinyBody(), model->config()).total.backward();
    const auto params = model->named_parameters();
    for (const char* name : {"dvae.encoder.posterior.hidden1.weight", "initial_state.head.output.weight"}) {
      const auto grad = params[name].grad();
      EXPECT_TRUE(grad.defined() && grad.abs().sum().item<double>() > 0) << name;
    }
    for (const auto& p : model->dvae()->decoder()->parameters()) EXPECT_FALSE(p.grad().defined());
  }
}

TEST(MotionDenoiser, MaskedEntriesHaveNoInfluence) {
  // A masked joint in the raw observation is filled before any network sees it, so
  // perturbing it changes neither the loss nor the outputs.
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser();
  model->eval();
  Observation obs = NoisyJointObservation(SyntheticMotion(10), body, 0.02);
  obs.mask[4][6] = false;
  JointIkOptions ik;
  ik.iterations = 5;
  auto run = [&](const Observation& o) {
    torch::NoGradGuard g;
    const ObservationClip clip = ClipFromObservation(o, body, "obs", ik);
    const ClipWindows w = MakeClipWindows(clip, 6, 3, true);
    const DenoiserOutput out = model->Forward(w.batch, false);
    return std::make_pair(DenoiserLoss(out, w.batch, body, model->config()).total.item<double>(),
                          torch::cat({out.mu_x.flatten(), out.noise.alpha.flatten()}));
  };
  const auto [loss0, out0] = run(obs);
  Observation perturbed = obs;
  perturbed.joints = obs.joints.clone();
  perturbed.joints[4][6] = torch::tensor({5.0, -3.0, std::nan("")}, torch::kFloat64);
  const auto [loss1, out1] = run(perturbed);
  EXPECT_EQ(loss0, loss1);
  EXPECT_TRUE(torch::equal(out0, out1));
  // Whereas an observed joint does change them.
  Observation moved = obs;
  moved.joints = obs.joints.clone();
  moved.joints[4][5][0] += 0.5;
  EXPECT_NE(run(moved).first, loss0);
}

}  // namespace
}  // namespace mdvae
