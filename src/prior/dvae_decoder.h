// The generative half of Motion-DVAE (seed Sec. 1.1, Eq. 1):
//   h_0 = d_ini(x0)                     (both LSTM states h0 and c0)
//   h_t = d_h(h_{t-1}, z_t)             (one LSTM, shared by the two heads)
//   mu_x(t) = d_x(h_t)                  p(x_t | z_{1:t}, x0) = N(mu_x, I)
//     (config decoder_output "offset": mu_x(t) = x0 + std * d_x(h_t);
//      "velocity": mu_x(t) = x0 + sum_{s<=t} (step_mean + step_std * d_x(h_s)); see dvae_config.h)
//   [mu_z, logvar_z](t+1) = d_z(h_t)    p(z_{t+1} | z_{1:t}, x0); z_1's prior is d_z(h_0)
// DvaeDecoder holds d_ini, d_h and d_x; LatentPrior holds d_z.
#pragma once

#include <torch/torch.h>

#include "prior/dvae_module_options.h"
#include "prior/mlp.h"
#include "prior/state_normalizer.h"

namespace mdvae {

class DvaeDecoderImpl : public torch::nn::Module {
 public:
  explicit DvaeDecoderImpl(const DvaeDecoderOptions& options);

  LstmState Initial(const torch::Tensor& x0);                         // [B,D] -> h0, c0 [B,H]
  LstmState Step(const torch::Tensor& z_t, const LstmState& state);   // z_t [B,Z]
  // Step over a whole known latent sequence z [B,T,Z] -> h_1..h_T [B,T,H] (`last`, when
  // given, gets h_T, c_T). The same arithmetic as T Steps, with every z_t projected in one
  // matrix product instead of T small ones.
  torch::Tensor Unroll(const torch::Tensor& z, const LstmState& initial, LstmState* last = nullptr);
  // h [B,T,H] (or [B,H]), x0 [B,D] -> mu_x [B,T,D] (or [B,D]); x0 is read by "offset" and
  // "velocity" only. "velocity" needs the whole sequence h_1..h_T ([B,T,H]): a [B,H] h is
  // read as h_1.
  torch::Tensor Mean(const torch::Tensor& h, const torch::Tensor& x0);
  // mu_x(t) from h_t [B,H] and mu_x(t-1) [B,D] (x0 for t = 1), one frame at a time, as Mean()
  // computes it for the whole sequence: the posterior chain of "residual" models needs it.
  torch::Tensor NextMean(const torch::Tensor& h_t, const torch::Tensor& previous_mean, const torch::Tensor& x0);
  // The per-dimension scale [D] of a step x_t - mu_x(t-1): the steps' std ("velocity"),
  // else the state's std.
  torch::Tensor StepScale() const;

  DecoderInitialState initial_state() const { return initial_state_; }
  torch::nn::LSTMCell lstm() const { return lstm_; }
  Mlp output() const { return output_; }
  StateNormalizer normalizer() const { return normalizer_; }
  // The steps' scale of the "velocity" form; null for the other forms.
  StateNormalizer step_normalizer() const { return step_normalizer_; }

 private:
  // Parameter names: initial_state.mlp.*, lstm.{weight_ih,weight_hh,bias_ih,bias_hh}, output.*;
  // buffers normalizer.{mean,std}. d_ini reads the normalised x0; Mean() denormalises d_x.
  // Buffers step_normalizer.{mean,std} exist only in "velocity" models, so the checkpoints of
  // the other forms keep their keys.
  bool offset_output_ = false;
  bool velocity_output_ = false;
  StateNormalizer normalizer_{nullptr};
  StateNormalizer step_normalizer_{nullptr};
  DecoderInitialState initial_state_{nullptr};
  torch::nn::LSTMCell lstm_{nullptr};
  Mlp output_{nullptr};
};
TORCH_MODULE(DvaeDecoder);

struct GaussianParams {
  torch::Tensor mu;
  torch::Tensor logvar;  // log of the (diagonal) variance
};

// d_z: the prior of the next latent from a decoder hidden state.
class LatentPriorImpl : public torch::nn::Module {
 public:
  explicit LatentPriorImpl(const LatentPriorOptions& options);
  GaussianParams forward(const torch::Tensor& h);  // [...,H] -> mu, logvar [...,Z]

 private:
  int64_t latent_dim_;
  Mlp head_{nullptr};  // "head.*"
};
TORCH_MODULE(LatentPrior);

}  // namespace mdvae
