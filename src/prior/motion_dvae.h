// Motion-DVAE (seed Sec. 1.1-1.2): decoder d_ini/d_h/d_x, latent prior d_z and
// encoder e_ini/e_lat/e_data/e_glob, on batch-first windows [B, T+1, D]
// whose frame 0 is x0. Parameter names (checkpoint keys) are stable:
//   decoder.initial_state.mlp.*  decoder.lstm.*  decoder.output.*
//   prior.head.*
//   encoder.initial_state.mlp.*  encoder.latent_lstm.*  encoder.data_lstm.*  encoder.posterior.*
// To fine-tune the encoder alone, freeze decoder() and prior() parameters.
#pragma once

#include <torch/torch.h>

#include "config/dvae_config.h"
#include "prior/dvae_decoder.h"
#include "prior/dvae_encoder.h"

namespace mdvae {

struct DvaeOutput {
  torch::Tensor mu_x;      // [B,T,D] decoder means of x_1..x_T
  torch::Tensor z;         // [B,T,Z] latents used (samples, or posterior means)
  torch::Tensor mu_q;      // [B,T,Z] posterior q(z_t | z_{1:t-1}, x_{t:T}, x0)
  torch::Tensor logvar_q;  // [B,T,Z]
  torch::Tensor mu_p;      // [B,T,Z] prior p(z_t | z_{1:t-1}, x0)
  torch::Tensor logvar_p;  // [B,T,Z]
  torch::Tensor h;         // [B,T,H] decoder hidden states h_1..h_T
};

struct DecoderOutput {
  torch::Tensor mu_x;      // [B,T,D]
  torch::Tensor mu_p;      // [B,T,Z]; row t is the prior of z_t given z_{<t} (from h_{t-1})
  torch::Tensor logvar_p;  // [B,T,Z]
  torch::Tensor h;         // [B,T,H] h_1..h_T
};

struct LatentPath {
  torch::Tensor z;       // [B,T,Z] latents used (samples, or posterior means)
  torch::Tensor mu;      // [B,T,Z] q(z_t | z_{1:t-1}, x_{t:T}, x0)
  torch::Tensor logvar;  // [B,T,Z]
};

struct PriorRollout {
  torch::Tensor z;  // [B,T,Z] latents drawn from the prior
  DecoderOutput decoded;
};

class MotionDvaeImpl : public torch::nn::Module {
 public:
  explicit MotionDvaeImpl(const DvaeConfig& config);

  // window [B, T+1, D] (any T >= 1). sample: reparameterised draws
  // z = mu + exp(logvar/2) * eps (training); otherwise z = mu_q (evaluation).
  DvaeOutput Forward(const torch::Tensor& window, bool sample,
                     c10::optional<at::Generator> generator = c10::nullopt);

  // Eq. 2's posterior chain: from h^data [B,T,H] (encoder()->DataStates) and
  // h^lat_0 = e_ini(x0), z_t ~ q(z_t | h^lat_{t-1}, h^data_t), h^lat_t = e_lat(h^lat_{t-1}, z_t).
  // With config posterior_state "decoder", `latent` is the decoder's d_ini(x0) and the chain
  // steps d_h instead of e_lat; with "residual" it also decodes mu_x(t-1) along the chain and
  // e_glob reads (x_t - mu_x(t-1)) / StepScale(), so x0 [B,D] and x = x_{1:T} [B,T,D] are
  // required there (and unused otherwise).
  LatentPath InferLatents(const torch::Tensor& h_data, LstmState latent, bool sample,
                          c10::optional<at::Generator> generator, const torch::Tensor& x0 = {},
                          const torch::Tensor& x = {});

  // The decoder + prior pass for given latents; differentiable w.r.t. z and x0
  // (the denoiser optimises z as a free variable). x0 [B,D], z [B,T,Z].
  DecoderOutput Decode(const torch::Tensor& x0, const torch::Tensor& z);

  // Rolls the prior out for T steps: z_t ~ p(z_t | z_{<t}, x0), then decodes.
  PriorRollout SamplePrior(const torch::Tensor& x0, int64_t T,
                           c10::optional<at::Generator> generator = c10::nullopt);

  // Sets the state normalisation (prior/state_normalizer.h) of decoder and
  // encoder alike; a new model is the identity until this is called.
  void SetStateStatistics(const StateStatistics& stats);

  const DvaeConfig& config() const { return config_; }
  DvaeDecoder decoder() const { return decoder_; }
  LatentPrior prior() const { return prior_; }
  DvaeEncoder encoder() const { return encoder_; }

 private:
  void CheckState(const torch::Tensor& x, int64_t dims, const char* what) const;

  DvaeConfig config_;
  DvaeDecoder decoder_{nullptr};
  LatentPrior prior_{nullptr};
  DvaeEncoder encoder_{nullptr};
};
TORCH_MODULE(MotionDvae);

// mu + exp(logvar / 2) * eps with eps ~ N(0, I) from `generator` (global RNG if none).
torch::Tensor ReparameterisedSample(const GaussianParams& p,
                                    c10::optional<at::Generator> generator);

}  // namespace mdvae
