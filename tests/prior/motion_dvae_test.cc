#include "prior/motion_dvae.h"

#include <ATen/CPUGeneratorImpl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "prior/dvae_loss.h"
#include "prior_test_util.h"

namespace mdvae {
namespace {

using prior_test::FiniteDifferences;
using prior_test::TinyConfig;

TEST(MotionDvae, ForwardShapes) {
  torch::manual_seed(0);
  const DvaeConfig c = TinyConfig();
  MotionDvae model(c);
  const auto window = torch::randn({2, c.window + 1, c.state_dim});
  const DvaeOutput out = model->Forward(window, /*sample=*/true);
  const std::vector<int64_t> bt_d{2, c.window, c.state_dim}, bt_z{2, c.window, c.latent_dim};
  EXPECT_EQ(out.mu_x.sizes(), bt_d);
  EXPECT_EQ(out.z.sizes(), bt_z);
  EXPECT_EQ(out.mu_q.sizes(), bt_z);
  EXPECT_EQ(out.logvar_q.sizes(), bt_z);
  EXPECT_EQ(out.mu_p.sizes(), bt_z);
  EXPECT_EQ(out.logvar_p.sizes(), bt_z);
  EXPECT_EQ(out.h.sizes(), (std::vector<int64_t>{2, c.window, c.lstm_hidden}));
}

TEST(MotionDvae, ParameterNamesAreStableCheckpointKeys) {
  MotionDvae model(TinyConfig());
  std::vector<std::string> names;
  for (const auto& p : model->named_parameters()) names.push_back(p.key());
  using ::testing::Contains;
  EXPECT_THAT(names, Contains("decoder.initial_state.mlp.hidden1.weight"));
  EXPECT_THAT(names, Contains("decoder.lstm.weight_ih"));
  EXPECT_THAT(names, Contains("decoder.lstm.bias_hh"));
  EXPECT_THAT(names, Contains("decoder.output.output.bias"));
  EXPECT_THAT(names, Contains("prior.head.norm2.weight"));
  EXPECT_THAT(names, Contains("encoder.initial_state.mlp.output.weight"));
  EXPECT_THAT(names, Contains("encoder.latent_lstm.weight_hh"));
  EXPECT_THAT(names, Contains("encoder.data_lstm.weight_ih_l0"));
  EXPECT_THAT(names, Contains("encoder.posterior.hidden1.weight"));
  // 3 + 1 + 2 MLPs of 10 tensors, 2 LSTM cells and 1 LSTM of 4 tensors each.
  EXPECT_EQ(names.size(), 5u * 10 + 3 * 4);
  // The sub-modules hold disjoint parameter sets that cover the whole model.
  EXPECT_EQ(model->decoder()->parameters().size() + model->prior()->parameters().size() +
                model->encoder()->parameters().size(),
            names.size());
}

TEST(MotionDvae, ForwardWithoutSamplingUsesPosteriorMeansAndDecodeAgrees) {
  torch::manual_seed(1);
  const DvaeConfig c = TinyConfig();
  MotionDvae model(c);
  const auto window = torch::randn({3, c.window + 1, c.state_dim});
  const DvaeOutput out = model->Forward(window, /*sample=*/false);
  EXPECT_TRUE(torch::equal(out.z, out.mu_q));
  const DecoderOutput dec = model->Decode(window.select(1, 0), out.z);
  EXPECT_TRUE(torch::allclose(dec.mu_x, out.mu_x));
  EXPECT_TRUE(torch::allclose(dec.mu_p, out.mu_p));
  EXPECT_TRUE(torch::allclose(dec.logvar_p, out.logvar_p));
  EXPECT_TRUE(torch::allclose(dec.h, out.h));
}

// d_x's last layer emits `value` whatever h is (zero weights, constant bias).
void MakeOutputHeadConstant(MotionDvae& model, double value) {
  torch::NoGradGuard g;
  model->decoder()->output()->named_parameters()["output.weight"].zero_();
  model->decoder()->output()->named_parameters()["output.bias"].fill_(value);
}

TEST(MotionDvae, OffsetOutputIsADisplacementFromX0ScaledByTheStateStd) {
  torch::manual_seed(11);
  DvaeConfig c = TinyConfig();
  c.decoder_output = "offset";
  MotionDvae model(c);
  const auto std = torch::rand({c.state_dim}) + 0.5;
  model->SetStateStatistics({torch::randn({c.state_dim}), std, {}, {}});
  const auto x0 = torch::randn({2, c.state_dim});
  const auto z = torch::randn({2, 4, c.latent_dim});
  MakeOutputHeadConstant(model, 0.5);
  // Zero weights, bias 0.5: every frame is x0 + 0.5 * std, whatever z is.
  const auto mu = model->Decode(x0, z).mu_x;
  EXPECT_TRUE(torch::allclose(mu, (x0 + 0.5 * std).unsqueeze(1).expand({2, 4, c.state_dim})));
  // The same weights read as "absolute" give mean + 0.5 * std, independent of x0.
  c.decoder_output = "absolute";
  MotionDvae absolute(c);
  absolute->SetStateStatistics({torch::zeros({c.state_dim}), std, {}, {}});
  MakeOutputHeadConstant(absolute, 0.5);
  EXPECT_TRUE(torch::allclose(absolute->Decode(x0, z).mu_x, (0.5 * std).expand({2, 4, c.state_dim})));
}

TEST(MotionDvae, VelocityOutputSumsScaledStepsFromX0) {
  torch::manual_seed(12);
  DvaeConfig c = TinyConfig();
  c.decoder_output = "velocity";
  MotionDvae model(c);
  const auto step_mean = torch::randn({c.state_dim}) * 0.1;
  const auto step_std = torch::rand({c.state_dim}) + 0.5;
  model->SetStateStatistics({torch::randn({c.state_dim}), torch::rand({c.state_dim}) + 0.5, step_mean, step_std});
  const auto x0 = torch::randn({2, c.state_dim});
  const auto z = torch::randn({2, 4, c.latent_dim});
  MakeOutputHeadConstant(model, 0.5);
  // Zero weights, bias 0.5: frame t (1-based) is x0 + t * (step_mean + 0.5 * step_std).
  const auto mu = model->Decode(x0, z).mu_x;
  const auto step = step_mean + 0.5 * step_std;
  for (int64_t t = 0; t < 4; ++t) {
    EXPECT_TRUE(torch::allclose(mu.select(1, t), x0 + static_cast<double>(t + 1) * step, 1e-5, 1e-5)) << t;
  }
  // Without step statistics the form cannot be set up.
  MotionDvae other(c);
  EXPECT_THROW(other->SetStateStatistics({torch::zeros({c.state_dim}), torch::ones({c.state_dim}), {}, {}}), Error);
  // The other forms have no step buffers, so their checkpoints keep their keys.
  c.decoder_output = "offset";
  for (const auto& b : MotionDvae(c)->named_buffers()) EXPECT_EQ(b.key().find("step_normalizer"), std::string::npos);
}

TEST(MotionDvae, DecoderPosteriorStateStepsTheDecoderLstm) {
  // With posterior_state "decoder" the posterior chain is the decoder's own recurrence: the
  // h it reads at step t is the decoded h_{t-1}, so q(z_t) agrees with e_glob applied to the
  // decoder states of the z drawn (Decode), while the encoder's e_lat plays no part.
  torch::manual_seed(13);
  DvaeConfig c = TinyConfig();
  c.posterior_state = "decoder";
  MotionDvae model(c);
  const auto window = torch::randn({2, 5, c.state_dim});
  const DvaeOutput out = model->Forward(window, /*sample=*/false);
  const auto x0 = window.select(1, 0);
  const DecoderOutput dec = model->Decode(x0, out.z);
  const auto h_prev = torch::cat({model->decoder()->Initial(x0).h.unsqueeze(1), dec.h.slice(1, 0, -1)}, 1);
  const auto terms = model->encoder()->PosteriorDataTerm(model->encoder()->DataStates(window.slice(1, 1)));
  for (int64_t t = 0; t < 4; ++t) {
    const GaussianParams q = model->encoder()->PosteriorStep(h_prev.select(1, t), terms.select(1, t));
    EXPECT_TRUE(torch::allclose(q.mu, out.mu_q.select(1, t), 1e-5, 1e-6)) << t;
  }
  // e_lat gets no gradient in this form.
  DvaeLoss(model->Forward(window, true, at::detail::createCPUGenerator(1)), window, {}).total.backward();
  for (const auto& p : model->encoder()->named_parameters()) {
    if (p.key().rfind("latent_lstm.", 0) == 0) {
      EXPECT_FALSE(p.value().grad().defined() && p.value().grad().abs().sum().item<double>() > 0) << p.key();
    }
  }
  c.posterior_state = "sideways";
  EXPECT_THROW(c.Validate("cfg"), Error);
}

TEST(MotionDvae, ResidualPosteriorReadsTheDecodedMotionsError) {
  // posterior_state "residual": q(z_t) = e_glob([h_{t-1}, (x_t - mu_x(t-1)) / scale, h^data_t])
  // with the decoder's h_{t-1} and mean mu_x(t-1) of the z drawn (mu_x(0) = x0). Checked
  // against an independent Decode of the posterior means, for both the step-summing and the
  // per-frame decoder forms.
  for (const char* form : {"velocity", "absolute"}) {
    torch::manual_seed(17);
    DvaeConfig c = TinyConfig();
    c.decoder_output = form;
    c.posterior_state = "residual";
    MotionDvae model(c);
    StateStatistics stats{torch::rand({c.state_dim}) - 0.5, torch::rand({c.state_dim}) + 0.5, {}, {}};
    stats.step_mean = 0.1 * torch::randn({c.state_dim});
    stats.step_std = torch::rand({c.state_dim}) + 0.2;
    model->SetStateStatistics(stats);
    const auto window = torch::randn({2, 5, c.state_dim});
    const DvaeOutput out = model->Forward(window, /*sample=*/false);
    const auto x0 = window.select(1, 0);
    const DecoderOutput dec = model->Decode(x0, out.z);
    const auto h_prev = torch::cat({model->decoder()->Initial(x0).h.unsqueeze(1), dec.h.slice(1, 0, -1)}, 1);
    const auto mean_prev = torch::cat({x0.unsqueeze(1), dec.mu_x.slice(1, 0, -1)}, 1);
    const auto scale = std::string(form) == "velocity" ? stats.step_std : stats.std;
    const auto terms = model->encoder()->PosteriorDataTerm(model->encoder()->DataStates(window.slice(1, 1)));
    for (int64_t t = 0; t < 4; ++t) {
      const auto r = (window.select(1, t + 1) - mean_prev.select(1, t)) / scale;
      const GaussianParams q = model->encoder()->PosteriorStep(h_prev.select(1, t), terms.select(1, t), r);
      EXPECT_TRUE(torch::allclose(q.mu, out.mu_q.select(1, t), 1e-4, 1e-5)) << form << " " << t;
    }
    // The first layer's input grows by D, and the step refuses a missing residual.
    EXPECT_EQ(model->encoder()->named_parameters()["posterior.hidden1.weight"].size(1),
              2 * c.lstm_hidden + c.state_dim);
    EXPECT_THROW(model->encoder()->PosteriorStep(h_prev.select(1, 0), terms.select(1, 0)), Error);
  }
}

TEST(MotionDvae, SamplingIsReproducibleWithAGenerator) {
  torch::manual_seed(2);
  const DvaeConfig c = TinyConfig();
  MotionDvae model(c);
  const auto window = torch::randn({2, c.window + 1, c.state_dim});
  const auto a = model->Forward(window, true, at::detail::createCPUGenerator(7));
  const auto b = model->Forward(window, true, at::detail::createCPUGenerator(7));
  const auto d = model->Forward(window, true, at::detail::createCPUGenerator(8));
  EXPECT_TRUE(torch::equal(a.z, b.z));
  EXPECT_FALSE(torch::allclose(a.z, d.z));
  EXPECT_FALSE(torch::allclose(a.z, a.mu_q));
}

TEST(MotionDvae, DecoderIsCausalInZ) {
  torch::manual_seed(3);
  const DvaeConfig c = TinyConfig();
  MotionDvae model(c);
  const auto x0 = torch::randn({2, c.state_dim});
  const auto z = torch::randn({2, c.window, c.latent_dim});
  const int64_t k = 3;
  auto z2 = z.clone();
  z2.select(1, k) += 1.0;
  const auto a = model->Decode(x0, z), b = model->Decode(x0, z2);
  // mu_x(t) depends on z_{1..t}; the prior of z_t on z_{1..t-1}.
  EXPECT_TRUE(torch::equal(a.mu_x.slice(1, 0, k), b.mu_x.slice(1, 0, k)));
  EXPECT_FALSE(torch::allclose(a.mu_x.select(1, k), b.mu_x.select(1, k)));
  EXPECT_TRUE(torch::equal(a.mu_p.slice(1, 0, k + 1), b.mu_p.slice(1, 0, k + 1)));
  EXPECT_FALSE(torch::allclose(a.mu_p.select(1, k + 1), b.mu_p.select(1, k + 1)));
}

TEST(MotionDvae, FirstPriorComesFromInitialStateOnly) {
  torch::manual_seed(4);
  const DvaeConfig c = TinyConfig();
  MotionDvae model(c);
  const auto x0 = torch::randn({2, c.state_dim});
  const auto dec = model->Decode(x0, torch::randn({2, 4, c.latent_dim}));
  const GaussianParams p1 = model->prior()(model->decoder()->Initial(x0).h);
  EXPECT_TRUE(torch::allclose(dec.mu_p.select(1, 0), p1.mu));
  EXPECT_TRUE(torch::allclose(dec.logvar_p.select(1, 0), p1.logvar));
}

TEST(MotionDvae, DataLstmIsAntiCausal) {
  torch::manual_seed(5);
  const DvaeConfig c = TinyConfig();
  MotionDvae model(c);
  const auto x = torch::randn({2, c.window, c.state_dim});
  const int64_t k = 2;
  auto x2 = x.clone();
  x2.select(1, k) += 1.0;
  const auto a = model->encoder()->DataStates(x), b = model->encoder()->DataStates(x2);
  // h^data_t summarises x_{t..T}: frames after k are untouched.
  EXPECT_TRUE(torch::allclose(a.slice(1, k + 1), b.slice(1, k + 1)));
  EXPECT_FALSE(torch::allclose(a.slice(1, 0, k + 1), b.slice(1, 0, k + 1)));
  // The last row has seen x_T alone: equal to running the LSTM on that one frame.
  const auto last = model->encoder()->DataStates(x.slice(1, c.window - 1));
  EXPECT_TRUE(torch::allclose(a.select(1, c.window - 1), last.select(1, 0), 1e-5, 1e-6));
}

TEST(MotionDvae, SamplePriorDecodesItsOwnLatents) {
  torch::manual_seed(6);
  const DvaeConfig c = TinyConfig();
  MotionDvae model(c);
  const auto x0 = torch::randn({2, c.state_dim});
  const PriorRollout r = model->SamplePrior(x0, 5, at::detail::createCPUGenerator(3));
  ASSERT_EQ(r.z.sizes(), (std::vector<int64_t>{2, 5, c.latent_dim}));
  const DecoderOutput dec = model->Decode(x0, r.z);
  EXPECT_TRUE(torch::allclose(r.decoded.mu_x, dec.mu_x));
  EXPECT_TRUE(torch::allclose(r.decoded.mu_p, dec.mu_p));
  const PriorRollout again = model->SamplePrior(x0, 5, at::detail::createCPUGenerator(3));
  EXPECT_TRUE(torch::equal(r.z, again.z));
}

TEST(MotionDvae, BadShapesAreErrors) {
  const DvaeConfig c = TinyConfig();
  MotionDvae model(c);
  try {
    model->Forward(torch::zeros({2, 4, c.state_dim + 1}), false);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "MotionDvae: window [B,T+1,D] must be 3-d with last dimension 5, got [2, 4, 6]");
  }
  EXPECT_THROW(model->Forward(torch::zeros({2, 1, c.state_dim}), false), Error);
  EXPECT_THROW(model->Decode(torch::zeros({2, c.state_dim}), torch::zeros({3, 4, c.latent_dim})), Error);
}

// The ELBO of a whole Forward pass (sampling with a re-seeded generator, so the
// noise is a fixed function) against central differences, in double.
TEST(MotionDvae, ForwardGradientMatchesFiniteDifferences) {
  torch::manual_seed(7);
  const DvaeConfig c = TinyConfig(4);
  MotionDvae model(c);
  model->to(torch::kDouble);
  auto window = torch::randn({2, 5, c.state_dim}, torch::kDouble);
  auto loss_of = [&](const torch::Tensor& w) {
    const DvaeOutput out = model->Forward(w, true, at::detail::createCPUGenerator(11));
    DvaeLossOptions o;
    o.kl_weight = 0.7;
    return DvaeLoss(out, w, o).total;
  };
  auto w = window.clone().requires_grad_(true);
  model->zero_grad();
  loss_of(w).backward();
  const auto grad_w = w.grad().clone();
  auto f = [&] { return loss_of(window).item<double>(); };
  const std::vector<int64_t> idx{0, 3, 5, 17, 22, 39};  // x0 and later frames
  const auto fd = FiniteDifferences(f, window, idx);
  for (size_t i = 0; i < idx.size(); ++i) {
    EXPECT_NEAR(grad_w.view({-1})[idx[i]].item<double>(), fd[i], 1e-6 * (1 + std::fabs(fd[i])))
        << "window[" << idx[i] << "]";
  }
  // A few parameters of each part.
  auto params = model->named_parameters();
  for (const char* name : {"decoder.lstm.weight_ih", "decoder.initial_state.mlp.hidden1.weight",
                           "prior.head.output.weight", "encoder.data_lstm.weight_hh_l0",
                           "encoder.posterior.hidden2.weight", "encoder.latent_lstm.bias_ih"}) {
    torch::Tensor p = params[name];
    const auto analytic = p.grad().clone();
    const std::vector<int64_t> pidx{0, 5};
    const auto fdp = FiniteDifferences(f, p, pidx);
    for (size_t i = 0; i < pidx.size(); ++i) {
      EXPECT_NEAR(analytic.view({-1})[pidx[i]].item<double>(), fdp[i],
                  1e-6 * (1 + std::fabs(fdp[i])))
          << name << "[" << pidx[i] << "]";
    }
  }
}

TEST(MotionDvae, DecoderUnrollEqualsItsStepsInValueAndGradient) {
  torch::manual_seed(3);
  const DvaeConfig c = TinyConfig();
  MotionDvae model(c);
  model->to(torch::kFloat64);
  const auto x0 = torch::randn({3, c.state_dim}, torch::kFloat64);
  const auto z = torch::randn({3, 5, c.latent_dim}, torch::kFloat64).requires_grad_(true);
  const auto weights = torch::randn({3, 5, c.lstm_hidden}, torch::kFloat64);  // a linear read-out
  DvaeDecoder dec = model->decoder();
  const LstmState s0 = dec->Initial(x0);

  LstmState stepped = s0;
  std::vector<torch::Tensor> hs;
  for (int64_t t = 0; t < 5; ++t) hs.push_back((stepped = dec->Step(z.select(1, t), stepped)).h);
  const auto h_steps = torch::stack(hs, 1);
  const auto g_steps = torch::autograd::grad({(h_steps * weights).sum() + stepped.c.sum()}, {z})[0];

  LstmState last;
  const auto h_unroll = dec->Unroll(z, s0, &last);
  const auto g_unroll = torch::autograd::grad({(h_unroll * weights).sum() + last.c.sum()}, {z})[0];
  ASSERT_EQ(h_unroll.sizes(), h_steps.sizes());
  EXPECT_LT((h_unroll - h_steps).abs().max().item<double>(), 1e-12);
  EXPECT_LT((last.h - stepped.h).abs().max().item<double>(), 1e-12);
  EXPECT_LT((last.c - stepped.c).abs().max().item<double>(), 1e-12);
  EXPECT_LT((g_unroll - g_steps).abs().max().item<double>(), 1e-12);
  EXPECT_GT(g_steps.abs().max().item<double>(), 1e-3);  // the comparison is not of zeros
}

TEST(MotionDvae, DecodeIsDifferentiableInZAndX0) {
  torch::manual_seed(8);
  const DvaeConfig c = TinyConfig(4);
  MotionDvae model(c);
  model->to(torch::kDouble);
  auto x0 = torch::randn({1, c.state_dim}, torch::kDouble);
  auto z = torch::randn({1, 4, c.latent_dim}, torch::kDouble);
  const auto target = torch::randn({1, 4, c.state_dim}, torch::kDouble);
  auto loss_of = [&](const torch::Tensor& a, const torch::Tensor& b) {
    const DecoderOutput d = model->Decode(a, b);
    return ReconstructionLoss(d.mu_x, target) +
           GaussianKl(b, torch::zeros_like(b), d.mu_p, d.logvar_p);
  };
  auto xg = x0.clone().requires_grad_(true), zg = z.clone().requires_grad_(true);
  loss_of(xg, zg).backward();
  auto f = [&] { return loss_of(x0, z).item<double>(); };
  const auto fdz = FiniteDifferences(f, z, {0, 4, 11});
  const auto fdx = FiniteDifferences(f, x0, {0, 3});
  EXPECT_NEAR(zg.grad().view({-1})[0].item<double>(), fdz[0], 1e-6 * (1 + std::fabs(fdz[0])));
  EXPECT_NEAR(zg.grad().view({-1})[4].item<double>(), fdz[1], 1e-6 * (1 + std::fabs(fdz[1])));
  EXPECT_NEAR(zg.grad().view({-1})[11].item<double>(), fdz[2], 1e-6 * (1 + std::fabs(fdz[2])));
  EXPECT_NEAR(xg.grad().view({-1})[0].item<double>(), fdx[0], 1e-6 * (1 + std::fabs(fdx[0])));
  EXPECT_NEAR(xg.grad().view({-1})[3].item<double>(), fdx[1], 1e-6 * (1 + std::fabs(fdx[1])));
}

}  // namespace
}  // namespace mdvae
