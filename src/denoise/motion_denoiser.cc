#include "denoise/motion_denoiser.h"

#include "denoise/internal/regression_network.h"

namespace mdvae {

MotionDenoiserImpl::MotionDenoiserImpl(MotionDvae dvae, const DenoiserConfig& config)
    : config_(config), regression_cache_(std::make_shared<RegressionNetworkCache>()) {
  config_.Validate("denoiser config");
  const DvaeConfig& c = dvae->config();
  const int64_t hidden = config_.predictor_hidden > 0 ? config_.predictor_hidden : c.lstm_hidden;
  dvae_ = register_module("dvae", dvae);
  initial_state_ = register_module(
      "initial_state", InitialStatePredictor(InitialStatePredictorOptions(c.state_dim, hidden).mlp_hidden(c.mlp_hidden)));
  noise_ = register_module("noise", NoisePredictor(NoisePredictorOptions(c.lstm_hidden, config_.observation_dim)
                                                       .mlp_hidden(c.mlp_hidden)
                                                       .floor(config_.alpha_floor)));
  // q_gamma starts at the noise prior (a checkpoint load overwrites this).
  const double a0 = 0.5 * config_.noise_prior_lambda;
  noise_->StartAt(a0, a0 * config_.noise_prior_scale_cm * config_.noise_prior_scale_cm);
  for (auto& p : dvae_->decoder()->parameters()) p.set_requires_grad(false);
  for (auto& p : dvae_->prior()->parameters()) p.set_requires_grad(false);
  train(true);
}

void MotionDenoiserImpl::train(bool on) {
  torch::nn::Module::train(on);
  dvae_->decoder()->eval();
  dvae_->prior()->eval();
}

std::vector<torch::Tensor> MotionDenoiserImpl::TrainableParameters() const {
  std::vector<torch::Tensor> out = dvae_->encoder()->parameters();
  for (const auto& p : initial_state_->parameters()) out.push_back(p);
  for (const auto& p : noise_->parameters()) out.push_back(p);
  return out;
}

DenoiserOutput MotionDenoiserImpl::Forward(const DenoiserBatch& batch, bool sample,
                                           c10::optional<at::Generator> generator) {
  const DvaeConfig& c = dvae_->config();
  const auto& s = batch.states;
  CheckDenoiserBatch(batch, c.state_dim, config_.observation_dim);
  DenoiserOutput out;
  out.x0 = initial_state_->forward(s, dvae_->decoder()->normalizer()->Normalize(s));
  out.x0_sample = sample ? ReparameterisedSample(out.x0, generator) : out.x0.mu;

  // q_phi(z_t | z_{<t}, s_{t:T}, x0): the prior's posterior chain, with x0 from q_omega. Its
  // state starts from e_ini(x0), or from the frozen decoder's d_ini(x0) where the prior's chain
  // steps the decoder (posterior_state "decoder", "residual"); a "residual" chain reads the
  // observation states s_t against the means decoded so far, as the prior read x_t in training.
  auto encoder = dvae_->encoder();
  const auto s_1T = s.slice(1, 1);
  const LstmState start =
      c.posterior_from_decoder() ? dvae_->decoder()->Initial(out.x0_sample) : encoder->Initial(out.x0_sample);
  const LatentPath q =
      dvae_->InferLatents(encoder->DataStates(s_1T), start, sample, generator, out.x0_sample, s_1T);
  out.z = q.z;
  out.mu_q = q.mu;
  out.logvar_q = q.logvar;
  const DecoderOutput dec = dvae_->Decode(out.x0_sample, out.z);
  out.mu_x = dec.mu_x;
  out.mu_p = dec.mu_p;
  out.logvar_p = dec.logvar_p;
  const auto h0 = dvae_->decoder()->Initial(out.x0_sample).h;
  out.h = torch::cat({h0.unsqueeze(1), dec.h}, 1);
  out.noise = noise_->forward(out.h, batch.y, batch.mask);
  return out;
}

DenoiserOutput MotionDenoiserImpl::ForwardRegression(const DenoiserBatch& batch, int threads) const {
  return RunRegressionNetwork(*regression_network(), batch, threads);
}

std::shared_ptr<const RegressionNetwork> MotionDenoiserImpl::regression_network() const {
  return regression_cache_->Get(*this);
}

}  // namespace mdvae
