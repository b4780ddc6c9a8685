// The inference half of Motion-DVAE (seed Sec. 1.2, Eq. 2):
//   h^lat_0 = e_ini(x0)                           (h and c of the latent LSTM)
//   h^lat_t = e_lat(h^lat_{t-1}, z_t)
//   h^data_t = e_data(h^data_{t+1}, x_t)          anti-causal over x_{t:T}, zero initial state
//   [mu_phi, logvar_phi](t) = e_glob([h^lat_{t-1}, h^data_t])
// (config posterior_state "residual": e_glob([h_{t-1}, r_t, h^data_t]) with the decoder's h_{t-1}
//  and r_t = (x_t - mu_x(t-1)) / scale; see dvae_config.h)
#pragma once

#include <torch/torch.h>

#include "prior/dvae_module_options.h"
#include "prior/dvae_decoder.h"
#include "prior/mlp.h"
#include "prior/state_normalizer.h"

namespace mdvae {

class DvaeEncoderImpl : public torch::nn::Module {
 public:
  explicit DvaeEncoderImpl(const DvaeEncoderOptions& options);

  LstmState Initial(const torch::Tensor& x0);                        // e_ini
  // x_{1:T} [B,T,D] -> h^data [B,T,H]; row t summarises x_{t..T} only.
  torch::Tensor DataStates(const torch::Tensor& x);
  // e_glob on [h^lat_{t-1} (B,H), r_t (B,D), h^data_t (B,H)], in two parts: h^data's share of
  // its first layer (any leading dims, e.g. all t at once), then the step on h^lat_{t-1} and,
  // in "residual" models only (`residual_t` required there, ignored otherwise), r_t.
  torch::Tensor PosteriorDataTerm(const torch::Tensor& h_data);
  GaussianParams PosteriorStep(const torch::Tensor& h_lat_prev, const torch::Tensor& data_term_t,
                               const torch::Tensor& residual_t = {});
  LstmState Step(const torch::Tensor& z_t, const LstmState& state);  // e_lat

  EncoderInitialState initial_state() const { return initial_state_; }
  StateNormalizer normalizer() const { return normalizer_; }

 private:
  // Parameter names: initial_state.mlp.*, latent_lstm.*, data_lstm.*_l0, posterior.*
  // Buffers normalizer.{mean,std}: e_ini and e_data read normalised states.
  int64_t latent_dim_;
  int64_t lstm_hidden_;
  bool reads_residual_;
  StateNormalizer normalizer_{nullptr};
  EncoderInitialState initial_state_{nullptr};
  torch::nn::LSTMCell latent_lstm_{nullptr};
  torch::nn::LSTM data_lstm_{nullptr};
  Mlp posterior_{nullptr};
};
TORCH_MODULE(DvaeEncoder);

}  // namespace mdvae
