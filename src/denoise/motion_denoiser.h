// MotionDenoiser: Motion-DVAE turned into the unsupervised denoiser of the seed (Sec. 2,
// Eq. 6): q(x0, z, v | y) = q_omega(x0|y_{0:T}) prod_t q_phi(z_t|z_{<t}, y_{t:T}, x0) q_gamma(v_t|...).
// The decoder d_ini/d_h/d_x and the latent prior d_z are FROZEN (requires_grad false, eval):
// they are the motion prior. The encoder q_phi is the prior's own encoder, fine-tuned, with the
// prior's posterior chain (config posterior_state: e_lat from e_ini(x0), or the frozen d_h from
// d_ini(x0), "residual" also reading s_t - mu_x(t-1)); the initial-state and noise predictors
// are new (denoise/denoiser_networks.h).
// Parameter names (checkpoint keys): dvae.* (as MotionDvae), initial_state.*, noise.*
#pragma once

#include <torch/torch.h>

#include <memory>
#include <vector>

#include "denoise/denoiser_batch.h"
#include "config/denoiser_config.h"
#include "denoise/denoiser_networks.h"
#include "prior/motion_dvae.h"

namespace mdvae {

struct DenoiserOutput {
  GaussianParams x0;        // q_omega: [B,D]
  torch::Tensor x0_sample;  // [B,D] the x0 used (sample, or mu when not sampling)
  torch::Tensor z;          // [B,T,Z]
  torch::Tensor mu_q, logvar_q, mu_p, logvar_p;  // [B,T,Z]
  torch::Tensor mu_x;       // [B,T,D] decoder means of x_1..x_T
  torch::Tensor h;          // [B,L,H] decoder hidden states h_0 = d_ini(x0).h, h_1..h_T
  InverseGammaParams noise; // [B,L,66] for t = 0..T
};

class RegressionNetwork;
class RegressionNetworkCache;

class MotionDenoiserImpl : public torch::nn::Module {
 public:
  MotionDenoiserImpl(MotionDvae dvae, const DenoiserConfig& config);

  // sample: reparameterised draws of x0 and z (fine-tuning); else posterior means.
  DenoiserOutput Forward(const DenoiserBatch& batch, bool sample,
                         c10::optional<at::Generator> generator = c10::nullopt);
  // Forward(batch, false) without LibTorch ops (denoise/internal/regression_network.h; mu_p and
  // logvar_p undefined): what regression mode runs. The weights are copied on first use and
  // again whenever any parameter or buffer changed since (fine-tuning, a checkpoint load).
  // threads > 1 splits each layer between that many threads (RegressionNetwork::Forward).
  DenoiserOutput ForwardRegression(const DenoiserBatch& batch, int threads = 1) const;
  // That copy (thread-safe; shared by every caller until the weights change).
  std::shared_ptr<const RegressionNetwork> regression_network() const;

  // The encoder and both predictors (what fine-tuning optimises).
  std::vector<torch::Tensor> TrainableParameters() const;
  // Keeps the frozen decoder and prior in eval mode whatever `on` says.
  void train(bool on = true) override;

  // The settings it was built with; the inference settings among them are only the defaults
  // of Denoise (denoise/inference_options.h), which takes them with each call.
  const DenoiserConfig& config() const { return config_; }
  MotionDvae dvae() const { return dvae_; }

 private:
  DenoiserConfig config_;
  MotionDvae dvae_{nullptr};
  InitialStatePredictor initial_state_{nullptr};
  NoisePredictor noise_{nullptr};
  std::shared_ptr<RegressionNetworkCache> regression_cache_;
};
TORCH_MODULE(MotionDenoiser);

}  // namespace mdvae
